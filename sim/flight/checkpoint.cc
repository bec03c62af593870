#include "sim/flight/checkpoint.h"

#include <algorithm>
#include <cmath>

#include "slam/core/angles.h"
#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

// Peak of the minimum-jerk speed profile relative to the mean speed.
constexpr double kMinimumJerkPeak = 1.875;

// Signed shortest turn from a to b, degrees.
double TurnDeg(double a_deg, double b_deg) {
  return WrapAngle((b_deg - a_deg) * kDegToRad) / kDegToRad;
}

PlannedState Hover(const Checkpoint& p) {
  PlannedState s;
  s.position = p.position;
  s.attitude.yaw = {p.yaw_deg * kDegToRad, 0.0, 0.0};
  s.attitude.pitch = {p.pitch_deg * kDegToRad, 0.0, 0.0};
  return s;
}

}  // namespace

bool TransitOptions::Check() const {
  return speed_mps > 0.0 && yaw_rate_dps > 0.0 && min_transit_s > 0.0;
}

double TransitDuration(const Checkpoint& from, const Checkpoint& to,
                       const TransitOptions& o) {
  const double distance = (to.position - from.position).norm();
  const double turn = std::max(std::abs(TurnDeg(from.yaw_deg, to.yaw_deg)),
                               std::abs(to.pitch_deg - from.pitch_deg));
  return std::max({o.min_transit_s, kMinimumJerkPeak * distance / o.speed_mps,
                   kMinimumJerkPeak * turn / o.yaw_rate_dps});
}

CheckpointMotion::CheckpointMotion(std::vector<Checkpoint> points,
                                   const TransitOptions& options)
    : points_(std::move(points)) {
  PTISIM_CHECK(!points_.empty() && options.Check());
  double t = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) t += TransitDuration(points_[i - 1], points_[i], options);
    points_[i].arrive_s = t;
    t += points_[i].hover_s;
    points_[i].leave_s = t;
  }
  duration_s_ = t;
  PTISIM_CHECK(duration_s_ > 0.0) << "checkpoint plan of zero length";
}

PlannedState CheckpointMotion::At(double t_s) const {
  // The last point whose hover has begun at t_s.
  const auto it =
      std::upper_bound(points_.begin(), points_.end(), t_s,
                       [](double t, const Checkpoint& p) { return t < p.arrive_s; });
  if (it == points_.begin()) return Hover(points_.front());
  const Checkpoint& from = *(it - 1);
  if (t_s <= from.leave_s || it == points_.end()) return Hover(from);
  const Checkpoint& to = *it;
  const Scalar2 s = MinimumJerk(t_s - from.leave_s, to.arrive_s - from.leave_s);

  PlannedState out;
  const Eigen::Vector3d d = to.position - from.position;
  out.position = from.position + s.v * d;
  out.velocity = s.d1 * d;
  out.acceleration = s.d2 * d;
  const double yaw_turn = TurnDeg(from.yaw_deg, to.yaw_deg) * kDegToRad;
  const double pitch_turn = (to.pitch_deg - from.pitch_deg) * kDegToRad;
  out.attitude.yaw = Scalar2{from.yaw_deg * kDegToRad, 0.0, 0.0} + s * yaw_turn;
  out.attitude.pitch = Scalar2{from.pitch_deg * kDegToRad, 0.0, 0.0} + s * pitch_turn;
  return out;
}

}  // namespace ptisim::sim
