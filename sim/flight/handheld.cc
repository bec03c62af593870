#include "sim/flight/handheld.h"

#include <cmath>

#include "slam/core/angles.h"
#include "slam/core/check.h"

namespace ptisim::sim {

bool HandheldOptions::Check() const {
  return distance_m > 0.0 && amplitude_m >= 0.0 && period_s > 0.0 && ramp_s >= 0.0 &&
         duration_s > 2.0 * ramp_s && target.allFinite();
}

HandheldMotion::HandheldMotion(const HandheldOptions& options) : options_(options) {
  PTISIM_CHECK(options_.Check());
  const double yaw = options_.look_direction_deg * kDegToRad;
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0);
  lateral_ = Eigen::Vector3d(-forward.y(), forward.x(), 0.0);
  centre_ = options_.target - options_.distance_m * forward;
  centre_.z() = options_.height_m;
}

PlannedState HandheldMotion::At(double t_s) const {
  const HandheldOptions& o = options_;
  // Envelope: fade in over the first ramp, out over the last.
  Scalar2 envelope{1.0, 0.0, 0.0};
  if (o.ramp_s > 0.0) {
    const Scalar2 in = SmoothStep5(t_s / o.ramp_s);
    const Scalar2 out = SmoothStep5((o.duration_s - t_s) / o.ramp_s);
    const double r = o.ramp_s;
    envelope = Product({in.v, in.d1 / r, in.d2 / (r * r)},
                       {out.v, -out.d1 / r, out.d2 / (r * r)});
  }
  const double w = 2.0 * M_PI / o.period_s;
  const double arg = w * t_s + o.phase_deg * kDegToRad;
  const Scalar2 sweep{o.amplitude_m * std::sin(arg), o.amplitude_m * w * std::cos(arg),
                      -o.amplitude_m * w * w * std::sin(arg)};
  const Scalar2 offset = Product(envelope, sweep);

  PlannedState s;
  s.position = centre_ + offset.v * lateral_;
  s.velocity = offset.d1 * lateral_;
  s.acceleration = offset.d2 * lateral_;
  if (o.look_at_target) {
    s.attitude = LookAtAttitude(s.position, s.velocity, o.target);
  } else {
    const Eigen::Vector3d d = o.target - centre_;
    s.attitude.yaw = {o.look_direction_deg * kDegToRad, 0.0, 0.0};
    s.attitude.pitch = {std::atan2(d.z(), d.head<2>().norm()), 0.0, 0.0};
  }
  return s;
}

}  // namespace ptisim::sim
