#pragma once
// The camera's sensor and image pipeline: turns the renderer's linear scene
// radiance into the 8-bit image SLAM sees. Order of the stages, as in a real
// camera: exposure gain -> lens vignetting -> glare (bloom, streaks) -> shot
// and read noise in electrons -> clip at full well -> filmic tone curve ->
// sRGB encoding to 8 bit -> Rec.601 luma.
//
// "Exposed units" below are scene-linear values after the exposure gain and
// vignetting: metering puts the scene's log-average at target_grey (0.18 is
// mid grey, 1.0 a diffuse white), and the sensor clips at white_point.
//
// Noise is counter-based (slam/core/random.h): a pixel's noise depends only on
// (seed, frame_index, pixel_index, channel), so the bytes are the same on any
// number of threads.

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/render/frame.h"
#include "sim/render/scratch_pool.h"

namespace ptisim::sim {

class Sensor {
 public:
  // Defaults model a small UAV camera (DJI Zenmuse X3 class: 1/2.3" sensor,
  // ~94 deg diagonal field of view, f/2.8) at a 640x480 output.
  struct Options {
    double target_grey = 0.18;  // exposed value the metered brightness maps to
    double white_point = 4.0;   // exposed value where the sensor clips (full well) and
                                // the curve reaches 255; 4.0 gives ~4.5 stops over grey
    double metering_centre_sigma = 0.5;  // Gaussian centre weight of the meter, fraction
                                         // of the half-diagonal
    double metering_clip_stops = 2.0;    // log2 luminance clipped to the mean +- this
                                         // before averaging, stops

    double bloom_threshold = 1.0;  // exposed value above which light spreads (1 = white)
    double bloom_strength = 0.04;  // fraction of the above-threshold light scattered into
                                   // the glare halo; 0 = no bloom
    double bloom_radius = 0.05;    // widest glare scale (about its Gaussian sigma),
                                   // fraction of the image width
    double streak_strength = 0.0;  // fraction of the above-threshold light spread into a
                                   // horizontal + vertical streak cross; 0 = off, ~3e-4
                                   // gives faint sun streaks (1e-2 floods the frame)
    double streak_length = 0.1;    // e-folding length of the streaks, fraction of width

    double vignetting = 0.3;  // fraction of light lost at the image corners, [0, 1),
                              // cos^4-like radial falloff; 0 = none

    bool noise = true;                   // add shot and read noise
    double full_well_electrons = 10000;  // electrons at white_point per output pixel
                                         // (1.55 um pixels hold ~5k e-, binning to
                                         // 640x480 adds more)
    double read_noise_electrons = 3.0;   // read noise standard deviation, electrons

    int num_threads = 0;  // 0: TBB's default arena; 1: serial in the calling thread;
                          // n > 1: an arena of n threads. Output never depends on it.

    // True when every field is finite and in range (noise >= 0, full well > 0,
    // 0 < target_grey < white_point, vignetting in [0, 1), ...).
    bool Check() const;
  };

  // Throws slam::InputError naming the first bad option when !options.Check().
  explicit Sensor(const Options& options);

  // Turns linear scene radiance (CV_32FC3, RGB) into the camera's 8-bit image,
  // filling out->rgb (CV_8UC3, RGB order), out->gray (CV_8UC1, Rec.601 luma of
  // rgb, identical to cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY)),
  // out->saturated (CV_8UC1 0/255: any channel at 255) and out->exposure_gain;
  // `seed` and `frame_index` make the noise reproducible and independent per
  // frame. Other fields of *out are left untouched; out's buffers are reused
  // when they already have the right size.
  void Apply(const cv::Mat& radiance, double exposure_gain, uint64_t seed,
             uint64_t frame_index, RenderedFrame* out) const;

  // Gain that brings the scene's metered brightness (centre-weighted mean of
  // log luminance, clipped highlights) to the target grey: used by fixed and
  // auto exposure. Ignores vignetting; 1.0 when no pixel has positive
  // luminance.
  double MeteredGain(const cv::Mat& radiance) const;

  // Noise-free 8-bit output (unrounded, in [0, 255]) of one channel at an
  // exposed value: the tone curve then sRGB encoding, as Apply's LUT uses it.
  double Encode(double exposed) const;

  // Filmic tone curve (ACES fit by K. Narkowicz, 2015) rescaled so that
  // white_point maps to 1: display-linear value in [0, 1] of an exposed value.
  double ToneCurve(double exposed) const;

  // sRGB transfer function (IEC 61966-2-1) of a display-linear value in [0, 1].
  static double SrgbEncode(double linear);

  // The options this sensor was built with.
  const Options& options() const { return options_; }

 private:
  struct Scratch;  // glare buffers reused between frames (sensor.cc)

  // Half-resolution glare (bloom + streaks) in exposed units, already scaled by
  // the strengths, in scratch's buffers; empty when no pixel exceeds the threshold.
  cv::Mat Glare(const cv::Mat& radiance, double exposure_gain, Scratch* scratch) const;
  // Glare's steps. The bright pass: the exposed light above the threshold,
  // as 2x2 means at half resolution, into scratch->bright; false when there
  // is none. Bloom: the multi-scale pyramid of it (for an image `width`
  // wide) into scratch->glare.
  bool BrightPass(const cv::Mat& radiance, float gain, Scratch* scratch) const;
  void Bloom(int width, Scratch* scratch) const;

  Options options_;
  // k^2 of the vignetting falloff 1 / (1 + k^2 r^2)^2, r = 1 at the corners.
  double vignetting_k2_ = 0.0;
  std::vector<uint8_t> lut_;  // exposed [0, white_point] -> 8-bit output
  float lut_scale_ = 0.0f;    // LUT entries per exposed unit
  // Shared by copies of this Sensor; Apply may run concurrently.
  std::shared_ptr<ScratchPool<Scratch>> scratch_pool_;
};

}  // namespace ptisim::sim
