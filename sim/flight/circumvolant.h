#pragma once
// The circumvolant flight (Section 4.1, after [7]): an orbit around the
// tower at a fixed radius, level or with a climbing / undulating altitude,
// starting and stopping at rest with smooth speed ramps. The gimbal either
// keeps a target point on the optical axis or holds a fixed pitch while the
// heading faces the orbit centre.

#include <Eigen/Core>

#include "sim/flight/trajectory.h"

namespace ptisim::sim {

// An orbit; docs/configuration.md documents the matching YAML fields.
struct CircumvolantOptions {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // orbit centre, ENU x, y, m
  double radius_m = 3.0;                             // orbit radius, m
  double altitude_m = 1.7;               // height above the origin at the start, m
  double altitude_end_m = 1.7;           // height at the end (linear in progress), m
  double altitude_amplitude_m = 0.0;     // sinusoidal altitude swing, m
  double altitude_cycles_per_lap = 1.0;  // periods of that swing per lap
  double laps = 1.0;                     // turns around the centre
  double speed_mps = 0.0;          // cruise speed, m/s; <= 0: derived from duration_s
  double duration_s = 60.0;        // whole flight, s (used when speed_mps <= 0)
  double ramp_s = 3.0;             // start and stop speed ramps, s each
  bool clockwise = false;          // seen from above; false: counter-clockwise
  double start_angle_deg = -90.0;  // start position about the centre, from east CCW
  // Gimbal: look at `look_at` (true) or hold `pitch_deg` facing the centre.
  bool gimbal_look_at = true;
  Eigen::Vector3d look_at = Eigen::Vector3d(0.0, 0.0, 1.35);  // world ENU, m
  double pitch_deg = 0.0;  // fixed gimbal pitch, positive up, degrees
  bool Check() const;      // ranges valid
};

// The orbit as a function of time (exact derivatives by the chain rule).
class CircumvolantMotion : public PlannedMotion {
 public:
  // Options must pass Check() (the parser guarantees it).
  explicit CircumvolantMotion(const CircumvolantOptions& options);
  double duration_s() const override { return profile_.duration_s(); }
  PlannedState At(double t_s) const override;
  // Cruise speed along the orbit, m/s.
  double cruise_speed_mps() const { return profile_.cruise_speed(); }

 private:
  CircumvolantOptions options_;
  double length_m_ = 0.0;  // arc length of all laps
  RampedProfile profile_;
};

}  // namespace ptisim::sim
