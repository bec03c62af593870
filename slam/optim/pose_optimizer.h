#pragma once
// Motion-only bundle adjustment: the camera pose that best explains matched
// map points, with outlier rejection (ORB-SLAM's Optimizer::PoseOptimization,
// Mur-Artal et al., T-RO 2015, Sec. V-B / VI-A). Used by tracking on every
// frame, so it is built for speed (about a millisecond for 300 points).

#include <vector>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// One 2D-3D match: a map point and the undistorted pixel it was seen at.
struct PoseObservation {
  Eigen::Vector3d point_world;  // map point, world frame (m)
  Eigen::Vector2d pixel;        // undistorted pixel of the keypoint
  double inv_sigma2 = 1.0;      // information 1 / 1.2^(2 * octave), 1/px^2
};

struct PoseOptimizerOptions {
  int rounds = 4;                    // optimise-then-classify rounds (ORB-SLAM: 4)
  int iterations_per_round = 10;     // Levenberg-Marquardt iterations per round
  double chi2_threshold = 5.991;     // outlier above this whitened chi2 (95%, 2 dof)
  double huber_delta = 2.447651936;  // Huber threshold, whitened px (sqrt(5.991))
  int min_inliers = 3;               // stop early when fewer inliers remain
  // True when all counts are positive and thresholds positive and finite.
  bool Check() const;
};

struct PoseOptimizerSummary {
  int num_observations = 0;     // observations given
  int num_inliers = 0;          // observations classified inlier at the end
  int iterations = 0;           // LM iterations over all rounds
  double initial_rms_px = 0.0;  // RMS reprojection error at the input pose, final inliers
  double final_rms_px = 0.0;    // RMS reprojection error at the result, final inliers
};

// Refines `cam_from_world` from the observations (undistorted pixels; only
// fx fy cx cy of `camera` are used). Each round optimises over the current
// inliers (Huber loss in all rounds but the last), then re-tests every
// observation, so an outlier may come back. `inlier` (may be null) receives
// one flag per observation. Points behind the camera are outliers.
// Deterministic: the same input gives the same output bit for bit.
PoseOptimizerSummary OptimizePose(const PoseOptimizerOptions& options,
                                  const Camera& camera,
                                  const std::vector<PoseObservation>& observations,
                                  Rigid3d* cam_from_world, std::vector<bool>* inlier);

}  // namespace ptisim::slam
