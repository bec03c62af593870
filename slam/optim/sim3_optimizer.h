#pragma once
// Refinement of the similarity between two keyframes from matched map points
// (ORB-SLAM's Optimizer::OptimizeSim3, Mur-Artal et al., T-RO 2015,
// Sec. VII-B): used by loop closing after the RANSAC Sim(3) (Horn) estimate.

#include <vector>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"
#include "slam/geometry/sim3_ransac.h"

namespace ptisim::slam {

// Matches are the Sim3Match of slam/geometry/sim3_ransac.h (one type for
// the RANSAC estimate and its refinement).

struct Sim3OptimizerOptions {
  int initial_iterations = 5;       // LM iterations before outlier removal (ORB-SLAM: 5)
  int refine_iterations = 10;       // after removal (ORB-SLAM: 10, or 5 if none removed)
  double chi2_threshold = 10.0;     // outlier above this whitened chi2, either image
  double huber_delta = 3.16227766;  // Huber threshold, whitened px (ORB-SLAM: sqrt(10))
  int min_inliers = 10;             // fewer after the first run: failure (ORB-SLAM: 10)
  bool fix_scale = false;           // true for stereo / RGB-D (scale known)
  // Reprojection alone cannot observe the scale when the two camera centres
  // nearly coincide (the loop keyframe seen again from the same place): any
  // scale reprojects the same, and the solver wanders (seen: 1.05 -> 402).
  // The scale is then held at the input estimate (the 3-D/3-D RANSAC one,
  // which does observe it from the point depths) when the centres are closer
  // than `min_baseline_ratio` x the median depth in camera 1, or when a free
  // refinement moves it by more than a factor `max_scale_ratio`.
  double min_baseline_ratio = 0.005;
  double max_scale_ratio = 1.5;
  // True when counts are positive and thresholds positive and finite.
  bool Check() const;
};

struct Sim3OptimizerSummary {
  bool success = false;      // enough inliers; otherwise the input is left unchanged
  int num_inliers = 0;       // matches consistent in both images at the end
  std::vector<bool> inlier;  // per match
  double initial_rms_px =
      0.0;  // RMS reprojection error (both images) at the input, inliers
  double final_rms_px = 0.0;  // the same at the result
  int iterations = 0;         // LM iterations over both runs
  bool scale_held = false;    // the scale was unobservable and kept at the input
};

// Refines `cam1_from_cam2` (scale free unless fix_scale) minimising, per match,
// the reprojection of point2 into image 1 and of point1 (through the inverse)
// into image 2 with the Huber loss; matches with chi2 above the threshold in
// either image (or behind a camera) are dropped after the first run and the
// rest refined. The scale is held at the input when unobservable (see
// min_baseline_ratio, max_scale_ratio). Only fx fy cx cy of `camera` (shared by both
// keyframes) are used. Deterministic.
Sim3OptimizerSummary OptimizeSim3(const Sim3OptimizerOptions& options,
                                  const Camera& camera,
                                  const std::vector<Sim3Match>& matches,
                                  Sim3d* cam1_from_cam2);

}  // namespace ptisim::slam
