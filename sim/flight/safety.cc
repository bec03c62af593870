#include "sim/flight/safety.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

constexpr double kMaxSampleDt = 0.05;  // s

}  // namespace

std::optional<Clearance> FindViolation(const Trajectory& trajectory,
                                       const DistanceQuery& distance, double safety_m,
                                       double step_m, double t0_s, double t1_s) {
  PTISIM_CHECK(distance && step_m > 0.0 && safety_m > 0.0);
  std::optional<Clearance> worst;
  double t = t0_s;
  while (true) {
    const MotionState s = trajectory.Evaluate(t);
    const Eigen::Vector3d p = s.world_from_cam.translation;
    const double d = distance(p, safety_m + step_m);
    if (d < safety_m) {
      if (!worst || d < worst->distance_m) worst = Clearance{d, t, p};
    } else if (worst) {
      return worst;  // the first stretch inside the safety distance is over
    }
    if (t >= t1_s) break;
    // Step so that the camera moves at most step_m (speed is smooth, so the
    // current speed bounds the next step closely).
    const double speed = s.velocity_mps.norm();
    const double dt = std::min(kMaxSampleDt, step_m / std::max(speed, 1e-6));
    t = std::min(t1_s, t + dt);
  }
  return worst;
}

Clearance ClosestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const DistanceQuery& distance, double step_m, double cap_m) {
  PTISIM_CHECK(distance && step_m > 0.0);
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
  Clearance best{std::numeric_limits<double>::infinity(), 0.0, a};
  for (int i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    const Eigen::Vector3d p = a + f * (b - a);
    const double d = distance(p, cap_m);
    if (d < best.distance_m) best = Clearance{d, f, p};
  }
  return best;
}

bool IsInspectedStructure(ObjectClass c) {
  return c == ObjectClass::kTower || c == ObjectClass::kInsulator ||
         c == ObjectClass::kFitting;
}

StructureBounds ComputeStructureBounds(const Scene& scene) {
  StructureBounds b;
  b.min.setConstant(std::numeric_limits<double>::infinity());
  b.max.setConstant(-std::numeric_limits<double>::infinity());
  for (const Mesh& m : scene.meshes) {
    if (!IsInspectedStructure(m.object_class)) continue;
    for (const Eigen::Vector3f& v : m.positions) {
      b.min = b.min.cwiseMin(v.cast<double>());
      b.max = b.max.cwiseMax(v.cast<double>());
    }
  }
  return b;
}

double DefaultSafetyDistance(const Scene& scene) {
  const double height = ComputeStructureBounds(scene).height_m();
  if (!std::isfinite(height) || height <= 0.0) return 2.5;
  return 2.5 * std::min(1.0, height / 10.0);
}

}  // namespace ptisim::sim
