#pragma once
// Semi-dense depth of a reference keyframe's RoI pixels by the fusion-based
// direct method of PTI-SLAM (Sec. 3.2.1): per pixel, an epipolar ZNCC search
// in each later keyframe of the batch and inverse-depth Gaussian fusion.
//
// Scale: monocular SLAM maps have an arbitrary scale, so every constant of the
// paper (given in metres for d_ini = 3 m) is made dimensionless by d_ini and
// re-applied with the caller's `scene_depth` (median map-point depth of the
// reference keyframe, SLAM units). Scaling the map by s then scales every
// recovered depth by s and keeps the same pixels.

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

struct DirectDepthOptions {
  // Initial inverse-depth std times the initial depth: the paper's sigma =
  // 0.1 /m times d_ini = 3 m. The prior is N(1 / scene_depth, (0.3 / scene_depth)^2),
  // so the first search spans depths 0.53 .. 10 x scene_depth (1.6 .. 30 m).
  double initial_sigma_x_depth = 0.3;
  // Final inverse-depth std times d_ini above which an estimate is dropped:
  // about 1 % relative depth std. Our reading of Section 4.1's "threshold of
  // sigma ... 0.001": Section 3.2.1 calls sigma the "error-variance" and eq. 5
  // adds 3 sigma to a depth, so 0.001 m^2 of depth variance, a std of 3.2 cm,
  // 1.05 % of d_ini = 3 m. The std reading (0.001 /m x 3 m = 0.003) kept no
  // point at N = 6 and few at N = 10 (the paper: ~4,300 at every N), and
  // missed the centre string in 4 of 20 seeds; 0.01 mapped it in those four
  // (README, "The depth threshold"). The initial sigma above keeps the std
  // reading: a wider first search, robust to a poor d_ini.
  double final_sigma_x_depth = 0.0105;
  // Minimum gradient magnitude sqrt(gx^2 + gy^2) of a reference pixel, with
  // gx, gy from OpenCV's unnormalised 3x3 Sobel on 8-bit grey (grey levels).
  double gradient_threshold = 50.0;
  int block_px = 5;              // ZNCC block side, odd, >= 3 (pixels)
  double zncc_threshold = 0.85;  // a match needs ZNCC above this (eq. 4)
  double search_sigmas = 3.0;    // search mu +- this many sigma of inverse depth (eq. 5)
  // Fused matches a kept pixel needs (>= 1); 2: a second keyframe confirms the first.
  int min_observations = 2;
  // A pixel that found no match in this many searched keyframes is given up
  // (our choice, as LSD-SLAM drops pixels that keep failing: most of the
  // search time otherwise goes to RoI pixels of untextured or occluded
  // background that never match). 0 keeps searching every keyframe.
  int give_up_after_misses = 3;

  // True when every field is in range.
  bool Check() const;
};

// A keyframe image and its pose. cv::Mat shares data: copying is cheap.
struct DepthView {
  cv::Mat gray;            // CV_8UC1, undistorted, camera-sized
  Rigid3d cam_from_world;  // SLAM units
};

// The fused depth of one reference pixel.
struct DepthPixel {
  Eigen::Vector2i pixel = Eigen::Vector2i::Zero();  // reference image pixel (x, y)
  double inverse_depth =
      0.0;               // mu = 1 / z, z along the reference optical axis (1/SLAM units)
  double sigma = 0.0;    // std of inverse_depth (eq. 7 / 8), 1/SLAM units
  int observations = 0;  // later keyframes whose match was fused
  Eigen::Vector3d point_ref =
      Eigen::Vector3d::Zero();  // 3-D point, reference camera frame
};

// Counters of one EstimateDepths call.
struct DirectDepthStats {
  int selected = 0;  // mask pixels above the gradient threshold, block inside the image
  int searched = 0;  // (pixel, later view) epipolar searches run
  int matches = 0;   // searches with a ZNCC match above the threshold (fused)
  int kept = 0;      // pixels returned
};

// A Gaussian over inverse depth (Sec. 3.2.1, after Civera et al. [22]).
struct InverseDepthGaussian {
  double mean = 0.0;      // 1/SLAM units
  double variance = 0.0;  // (1/SLAM units)^2
};

// Estimates the depth of the `mask` pixels (CV_8UC1, nonzero = estimate it) of
// `reference` from `later` keyframes one by one (Sec. 3.2.1): epipolar search in
// mu +- 3 sigma (eq. 5-6), ZNCC best match above the threshold (eq. 4),
// inverse-depth Gaussian fusion (eq. 7) with the one-pixel geometric disparity
// uncertainty (eq. 8); drops estimates above the final sigma. The camera must
// have no distortion. Output is in row-major pixel order. Deterministic.
std::vector<DepthPixel> EstimateDepths(const Camera& camera, const DepthView& reference,
                                       const std::vector<DepthView>& later,
                                       const cv::Mat& mask, double scene_depth,
                                       const DirectDepthOptions& options,
                                       DirectDepthStats* stats = nullptr);
// The same with a prior depth d_ini per pixel (CV_32F, image size, > 0 where
// `mask` is set) in place of one scene depth: the caller's estimate of each
// object's distance (e.g. from the sparse map points it covers).
std::vector<DepthPixel> EstimateDepths(const Camera& camera, const DepthView& reference,
                                       const std::vector<DepthView>& later,
                                       const cv::Mat& mask, const cv::Mat& prior_depth,
                                       const DirectDepthOptions& options,
                                       DirectDepthStats* stats = nullptr);

// Eq. 4 on block_px x block_px blocks of CV_8UC1 images centred at integer
// pixels; NaN when a block is flat or leaves its image.
double Zncc(const cv::Mat& a, const Eigen::Vector2i& centre_a, const cv::Mat& b,
            const Eigen::Vector2i& centre_b, int block_px);

// Eq. 7: fuses an observation into an inverse-depth estimate.
InverseDepthGaussian FuseInverseDepth(const InverseDepthGaussian& estimate,
                                      const InverseDepthGaussian& observation);

// Eq. 8: std of inverse *range* (1 / distance from the reference centre) caused
// by a match error of `pixel_angle_rad` at the current camera. `ray_ref` is the
// unit viewing ray of the pixel, `range` its distance, `cur_centre_ref` the
// current camera centre, all in the reference camera frame.
double DisparityInverseRangeSigma(const Eigen::Vector3d& ray_ref, double range,
                                  const Eigen::Vector3d& cur_centre_ref,
                                  double pixel_angle_rad);

}  // namespace ptisim::slam
