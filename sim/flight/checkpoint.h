#pragma once
// Checkpoint inspection (Section 2.1.1, Figure 2): the UAV hovers at a
// sequence of points, each aimed at an examination target, joined by
// straight minimum-jerk transits. A transit starts and ends at rest with
// zero acceleration, so position, velocity and acceleration are continuous;
// yaw and gimbal pitch turn along the same minimum-jerk profile (the
// shorter way round).

#include <vector>

#include "sim/flight/trajectory.h"

namespace ptisim::sim {

// How transits between hover points are timed.
struct TransitOptions {
  double speed_mps = 2.0;      // peak speed of a transit, m/s
  double yaw_rate_dps = 30.0;  // peak yaw / pitch rate of a transit, deg/s
  double min_transit_s = 1.0;  // shortest transit, s
  bool Check() const;          // ranges valid
};

// Hover points and minimum-jerk transits as a function of time.
class CheckpointMotion : public PlannedMotion {
 public:
  // At least one point. Fills each point's arrive_s / leave_s. The flight
  // begins hovering at the first point and ends hovering at the last.
  CheckpointMotion(std::vector<Checkpoint> points, const TransitOptions& options);
  double duration_s() const override { return duration_s_; }
  PlannedState At(double t_s) const override;
  // The points with their schedule.
  const std::vector<Checkpoint>& points() const { return points_; }

 private:
  std::vector<Checkpoint> points_;
  double duration_s_ = 0.0;
};

// Duration of a minimum-jerk transit between two points, s: long enough that
// neither the peak speed (1.875 x mean) nor the peak yaw or pitch rate is
// exceeded, and at least min_transit_s.
double TransitDuration(const Checkpoint& from, const Checkpoint& to,
                       const TransitOptions& options);

}  // namespace ptisim::sim
