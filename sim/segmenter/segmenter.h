#pragma once
// A simulated segmentation network (the paper's SegNet, Section 3.2): turns
// the exact class and instance masks of a rendered frame into the binary
// insulator mask a trained network would output, with its typical failures:
// voids where glints or saturation blind it, ragged eroded or dilated edges,
// concavities (gaps between discs) filled in, small or distant strings
// missed, small false-positive blobs on steel and fittings, and a latency.
//
// Output labels: 0 = not insulator, 1 = insulator. Only the insulator class is
// kept (PTI-SLAM segments insulator strings only); the other ground-truth
// classes serve as context (where false positives fall).
//
// Temporal coherence: every noise field is smooth in time (changes over about
// `coherence_frames`) and anchored to its instance (coordinates relative to
// the instance's pixel centroid), so consecutive frames fail alike instead of
// flickering as white noise would. Deterministic: the mask is a pure function
// of (options, frame layers, seed, frame_index).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/render/frame.h"
#include "sim/scene/scene.h"

namespace ptisim::sim {

class SimulatedSegmenter {
 public:
  // Defaults: every effect off (the "perfect" profile).
  struct Options {
    // Missed strings: area term a = max / (1 + (area / half_area)^slope),
    // depth term b = max / (1 + (half_depth / depth)^slope), p = 1 - (1-a)(1-b).
    double miss_max_probability = 0.0;  // miss probability of a vanishing string, [0, 1]
    double miss_half_area_px = 150.0;   // visible area at which the area term is max / 2
    double miss_area_slope = 2.0;       // steepness of the area term, > 0
    double miss_half_depth_m = 0.0;     // median depth giving max / 2; 0: no depth term
    double miss_depth_slope = 4.0;      // steepness of the depth term, > 0

    // Voids.
    double glint_hole_probability = 0.0;  // blinded string pixels lost, fraction
    int glint_hole_grow_px = 0;           // blinded = (glint | saturated) dilated by this
    double void_fraction = 0.0;           // fraction of any predicted pixels lost, [0, 1)
    double void_scale_px = 5.0;           // feature size of the void patterns, pixels

    // Edges.
    double edge_bias_px = 0.0;   // mean boundary shift: < 0 erodes, > 0 dilates, pixels
    double edge_noise_px = 0.0;  // amplitude of the ragged boundary shift, +- pixels
    double edge_scale_px = 6.0;  // length scale of the raggedness along the edge, pixels
    int fill_gaps_px = 0;        // closing radius that fills gaps between discs, pixels

    // False-positive blobs: expected blobs per 1000 visible pixels of an
    // instance, by its sim::ObjectClass (sky and insulator are ignored).
    std::array<double, kNumObjectClasses> false_blobs_per_kpx{};
    double false_blob_radius_px = 4.0;    // mean blob radius, pixels
    int false_blob_lifetime_frames = 20;  // frames a blob persists before it is redrawn

    double coherence_frames = 20.0;  // frames over which noise fields and misses change
    int latency_frames = 0;          // frames from capture until the mask is ready

    // True when all fields are in range.
    bool Check() const;
  };

  // A built-in profile: "perfect" (exact insulator mask), "segnet-paper"
  // (calibrated to the paper's 92.3 % MPA / 88.6 % mIoU on the default scene),
  // "noisy", "poor". Throws slam::InputError listing the names when unknown.
  static Options Profile(const std::string& name);
  // The names Profile() accepts.
  static std::vector<std::string> ProfileNames();

  // Throws slam::InputError when options.Check() fails.
  explicit SimulatedSegmenter(const Options& options);

  // The network's mask for `frame`: CV_8UC1, 1 = insulator, 0 = not. Uses the
  // instance and object_class layers (required) and glint, saturated and
  // depth (each optional: an empty Mat disables the effects it drives).
  // `frame_index` is the time axis of the noise fields. Thread-safe.
  cv::Mat Segment(const RenderedFrame& frame, uint64_t seed, uint64_t frame_index) const;

  // Frames between a frame's capture and its mask; the caller delays delivery
  // (Segment itself has no state).
  int latency_frames() const { return options_.latency_frames; }
  // The options this segmenter was built with.
  const Options& options() const { return options_; }

 private:
  Options options_;
};

}  // namespace ptisim::sim
