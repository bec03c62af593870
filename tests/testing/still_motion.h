#pragma once
// A camera at rest at the world origin with the identity pose: the motion of
// the static IMU records the tests write and measure.

#include "sim/flight/trajectory.h"

namespace ptisim::testing {

inline sim::MotionState AtRest(double t_s) {
  sim::MotionState s;
  s.t_s = t_s;
  return s;
}

}  // namespace ptisim::testing
