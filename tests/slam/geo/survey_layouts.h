#pragma once
// Surveyed layouts and SLAM-frame copies of them for the slam/geo tests.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/core/random.h"
#include "slam/core/transform.h"
#include "tests/testing/random_draws.h"

namespace ptisim::testing {

using Points = std::vector<Eigen::Vector3d>;

// Insulators of the miniature_t_tower scene (survey.csv, ENU m): two on the
// crossarm, one on the peak (off the axis, at north -0.54 m) and four on
// stands. Without the peak string the layout is symmetric under a 180-degree
// turn about the vertical to within 4 cm.
inline Points MiniatureTower() {
  return {{-0.93519, -0.01558, 1.54340}, {0.94870, -0.00553, 1.53601},
          {-0.02223, -0.54268, 1.87681}, {-1.59054, -0.25262, 1.15518},
          {-1.61264, 0.26499, 1.01543},  {1.59887, -0.25821, 0.98139},
          {1.59756, 0.26603, 1.16438}};
}

// Insulators of the double_circuit scene: three crossarm pairs, symmetric
// under a 180-degree turn about the vertical.
inline Points DoubleCircuit() {
  return {{-3.63376, -0.00176, 21.22229}, {3.58933, -0.03716, 21.22794},
          {-4.78210, 0.02600, 25.23755},  {4.79840, 0.00711, 25.25423},
          {-3.58417, -0.02886, 29.25187}, {3.58265, 0.02870, 29.23603}};
}

// Insulators of the tower_35kv_t scene (survey.csv, seed 1): two under the
// crossarm, one on the peak. An isosceles triangle: a half turn about its
// axis of symmetry maps it onto itself within 2.4 cm, so the positions alone
// cannot tell the two crossarm strings apart.
inline Points TTower35kv() {
  return {{-2.38519, -0.01558, 12.69340},
          {2.39870, -0.00553, 12.68601},
          {-0.02223, -1.41268, 14.67681}};
}

// A monocular map's frame: about 1/2.4 of the metric scale, turned, shifted.
inline slam::Sim3d TrueEnuFromSlam() {
  return slam::Sim3d(2.4,
                     Eigen::Quaterniond(Eigen::AngleAxisd(
                         2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized())),
                     Eigen::Vector3d(12.0, -4.0, 30.0));
}

// SLAM-frame objects: survey points `order[k]`, plus `noise_m` per axis (ENU
// metres, seeded), mapped into the SLAM frame by the inverse of `enu_from_slam`.
inline Points ToSlam(const Points& enu, const std::vector<int>& order,
                     const slam::Sim3d& enu_from_slam, double noise_m, uint64_t seed) {
  slam::Rng rng(seed);
  const slam::Sim3d slam_from_enu = enu_from_slam.Inverse();
  Points out;
  for (int index : order) {
    const Eigen::Vector3d noise =
        DrawLastFirst<3>([&] { return rng.Normal(0, noise_m); });
    out.push_back(slam_from_enu * (enu[index] + noise));
  }
  return out;
}

}  // namespace ptisim::testing
