#pragma once
// Hand-held motion (Sections 4.5.1 and 4.5.2): the UAV is carried from side
// to side in front of a target at a fixed distance and height, facing it
// (against the sun in Table 5's extreme case). The sweep amplitude fades in
// and out with smooth ramps, so the camera starts and ends at rest. Hand
// tremor is a perturbation (PerturbationOptions::tremor).

#include <Eigen/Core>

#include "sim/flight/trajectory.h"

namespace ptisim::sim {

// A hand-held sweep; docs/configuration.md documents the YAML fields.
struct HandheldOptions {
  Eigen::Vector3d target = Eigen::Vector3d(0.0, 0.0, 1.35);  // what is faced, ENU, m
  // Mean viewing direction as a yaw from east, counter-clockwise, degrees:
  // 0 looks east (the camera stands west of the target), 90 looks north.
  double look_direction_deg = 0.0;
  double distance_m = 4.0;   // horizontal distance from the target to the sweep centre, m
  double height_m = 1.5;     // camera height, m
  double amplitude_m = 1.0;  // half-width of the side-to-side sweep, m
  double period_s = 8.0;     // one full left-right-left sweep, s
  double duration_s = 40.0;  // whole recording, s
  double ramp_s = 2.0;       // amplitude fades in and out over this, s each
  double phase_deg =
      0.0;  // phase of the sweep at t = 0, degrees (0: centre, moving left)
  bool look_at_target = true;  // true: keep the target centred; false: fixed heading
  bool Check() const;          // ranges valid
};

// The side-to-side sweep as a function of time.
class HandheldMotion : public PlannedMotion {
 public:
  // Options must pass Check() (the parser guarantees it).
  explicit HandheldMotion(const HandheldOptions& options);
  double duration_s() const override { return options_.duration_s; }
  PlannedState At(double t_s) const override;

 private:
  HandheldOptions options_;
  Eigen::Vector3d centre_;   // sweep centre, m
  Eigen::Vector3d lateral_;  // unit, to the camera's left
};

}  // namespace ptisim::sim
