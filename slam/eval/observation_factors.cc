#include "slam/eval/observation_factors.h"

#include <algorithm>
#include <cmath>

#include "slam/core/angles.h"
#include "slam/core/check.h"

namespace ptisim::slam {

ObservationFactors MeasureObservation(const ObservationGeometry& g) {
  const Eigen::Vector3d line_est = g.object_est - g.camera_est;
  const Eigen::Vector3d line_true = g.object_true - g.camera_true;
  ObservationFactors f;
  f.depth_error_m = std::abs(line_est.norm() - line_true.norm());
  f.location_error_m = (g.object_est - g.object_true).norm();
  f.slam_location_error_m = (g.camera_est - g.camera_true).norm();
  // atan2 of the cross and dot products stays exact for small angles.
  f.slam_orientation_error_deg =
      kRadToDeg * std::atan2(line_est.cross(line_true).norm(), line_est.dot(line_true));
  f.distance_m = line_true.norm();
  f.centre_offset_px = (g.object_px - g.image_centre_px).norm();
  for (const Eigen::Vector3d& c : g.batch_cameras_true)
    f.keyframe_movement_m = std::max(f.keyframe_movement_m, (c - g.camera_true).norm());
  return f;
}

std::optional<double> Correlation(const std::vector<double>& x,
                                  const std::vector<double>& y) {
  PTISIM_CHECK(x.size() == y.size());
  if (x.size() < 3) return std::nullopt;
  const double n = static_cast<double>(x.size());
  double mean_x = 0.0, mean_y = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    mean_x += x[i];
    mean_y += y[i];
  }
  mean_x /= n;
  mean_y /= n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - mean_x, dy = y[i] - mean_y;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx <= 0.0 || syy <= 0.0) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace ptisim::slam
