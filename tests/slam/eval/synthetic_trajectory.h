#pragma once
// Synthetic trajectories with closed-form truth for the slam/eval tests.

#include <cmath>
#include <vector>

#include "slam/core/sequence.h"
#include "slam/core/transform.h"

namespace ptisim::testing {

// `n` poses every `dt_ns` from `t0_ns` on a helix about the z axis (radius
// `radius_m`, one turn over the run, climbing 1 m), each camera looking at the
// axis: a circumvolant inspection flight, never collinear.
inline std::vector<slam::StampedPose> MakeOrbit(int n,
                                                slam::TimestampNs dt_ns = 50'000'000,
                                                slam::TimestampNs t0_ns = 0,
                                                double radius_m = 2.0) {
  std::vector<slam::StampedPose> poses;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const Eigen::Vector3d eye(radius_m * std::cos(a), radius_m * std::sin(a),
                              1.0 + static_cast<double>(i) / n);
    poses.push_back({t0_ns + i * dt_ns, slam::LookAt(eye, Eigen::Vector3d(0, 0, 1.2))});
  }
  return poses;
}

// `poses` mapped into another world by `b_from_a` (a similarity): positions
// and orientations, as a monocular SLAM map relates to the true world.
inline std::vector<slam::StampedPose> Transformed(
    const std::vector<slam::StampedPose>& poses, const slam::Sim3d& b_from_a) {
  std::vector<slam::StampedPose> out = poses;
  for (slam::StampedPose& p : out) {
    p.world_from_cam = slam::Rigid3d(b_from_a.rotation * p.world_from_cam.rotation,
                                     b_from_a * p.world_from_cam.translation);
  }
  return out;
}

// A fixed, generic similarity for tests.
inline slam::Sim3d SomeSim3(double scale = 0.37) {
  return slam::Sim3d(scale,
                     Eigen::Quaterniond(Eigen::AngleAxisd(
                         0.7, Eigen::Vector3d(1, -2, 0.5).normalized())),
                     Eigen::Vector3d(4.0, -1.5, 2.25));
}

}  // namespace ptisim::testing
