#pragma once
// Similarity between two keyframes from matched 3-D points, for loop
// closing: RANSAC over 3-point sets solved by Umeyama's method, inliers by
// reprojection in both images (ORB-SLAM's Sim3Solver, Mur-Artal & Tardos,
// T-RO 2017, sec. VI-B; Horn's closed form replaced by Eigen::umeyama).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// One matched map-point pair between keyframes 1 and 2.
struct Sim3Match {
  Eigen::Vector3d point1_cam1;  // keyframe 1's point, camera-1 coordinates
  Eigen::Vector3d point2_cam2;  // keyframe 2's point, camera-2 coordinates
  Eigen::Vector2d pixel1;       // its undistorted pixel in image 1
  Eigen::Vector2d pixel2;       // its undistorted pixel in image 2
  double sigma2_1_px2 = 1.0;    // keypoint variance in image 1 (octave scale^2)
  double sigma2_2_px2 = 1.0;    // keypoint variance in image 2 (octave scale^2)
};

struct Sim3RansacOptions {
  int max_iterations = 300;   // upper bound on 3-point draws
  int min_inliers = 20;       // fewer inliers after the refit: refuse
  double probability = 0.99;  // stop once an all-inlier draw is this likely
  // Squared reprojection gate in units of sigma^2 (chi-square 2 dof, 99 %).
  double chi2_threshold = 9.210;
  uint64_t seed = 0;  // RANSAC sampling seed

  // True when every field is in range.
  bool Check() const;
};

struct Sim3Result {
  Sim3d cam1_from_cam2;      // S12: point1 ~ S12 * point2
  std::vector<bool> inlier;  // per match
  int num_inliers = 0;       // count of true entries in `inlier`
};

// S12 from the matches by RANSAC, refit on all inliers at the end. A match is
// an inlier when S12 * point2 reprojects onto pixel1 and S12^-1 * point1 onto
// pixel2, each within chi2_threshold * sigma2 (and in front of the camera).
// Returns nullopt when fewer than min_inliers agree. Deterministic for a seed.
std::optional<Sim3Result> EstimateSim3Ransac(const Sim3RansacOptions& options,
                                             const Camera& camera,
                                             const std::vector<Sim3Match>& matches);

}  // namespace ptisim::slam
