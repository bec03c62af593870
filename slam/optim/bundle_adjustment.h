#pragma once
// Bundle adjustment of keyframe poses and map points on plain data: ORB-SLAM's
// local BA (Mur-Artal et al., T-RO 2015, Sec. VI-D) and, with only the first
// camera fixed, the full BA after map initialisation (Sec. IV-A, step 5).
// The caller copies its map into a BaProblem and the results back.

#include <vector>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// One keypoint: map point `point` seen by keyframe `camera` at `pixel`.
struct BaObservation {
  int camera = 0;           // index into BaProblem::cam_from_world
  int point = 0;            // index into BaProblem::points_world
  Eigen::Vector2d pixel;    // undistorted pixel
  double inv_sigma2 = 1.0;  // information 1 / 1.2^(2 * octave), 1/px^2
};

struct BaProblem {
  std::vector<Rigid3d> cam_from_world;        // keyframe poses (optimised unless fixed)
  std::vector<bool> camera_fixed;             // one per camera; at least one true
  std::vector<Eigen::Vector3d> points_world;  // map points, world (m), all optimised
  std::vector<BaObservation> observations;    // keypoint measurements
  // With one fixed camera at the world origin, a monocular problem can still
  // shrink or grow as a whole (the scale gauge). A free camera given here
  // keeps the norm of its translation, i.e. its distance to the origin, which
  // removes exactly that freedom; -1: none.
  int scale_anchor = -1;
};

struct BundleAdjustmentOptions {
  int initial_iterations = 5;        // LM iterations before outlier removal (ORB-SLAM: 5)
  int max_iterations = 10;           // LM iterations after removal, or of the only run
  double chi2_threshold = 5.991;     // outlier above this whitened chi2 (95%, 2 dof)
  double huber_delta = 2.447651936;  // Huber threshold, whitened px (sqrt(5.991))
  bool remove_outliers_and_refine = true;  // two runs as ORB-SLAM; false: one run
  int num_threads = 1;                     // Ceres threads (1 measured fastest here)
  // True when iteration counts, threads and thresholds are positive.
  bool Check() const;
};

struct BaSummary {
  std::vector<bool> inlier;  // per observation: chi2 <= threshold, depth > 0 at the end
  int num_inliers = 0;       // count of true in `inlier`
  double initial_rms_px = 0.0;  // RMS reprojection error of the input, final inliers
  double final_rms_px = 0.0;    // RMS reprojection error of the result, final inliers
  int iterations = 0;           // LM iterations over both runs
  bool converged = false;       // the last run stopped on a convergence tolerance
};

// Optimises the non-fixed cameras and every observed point (a point seen only
// by fixed cameras is optimised too) with the Huber loss. With
// remove_outliers_and_refine it then drops observations with chi2 above the
// threshold or behind the camera and runs again without the robust loss.
// Only fx fy cx cy of `camera` are used. At least one camera must be fixed
// (the gauge); with one, the map scale stays free. Deterministic.
BaSummary BundleAdjust(const BundleAdjustmentOptions& options, const Camera& camera,
                       BaProblem* problem);

}  // namespace ptisim::slam
