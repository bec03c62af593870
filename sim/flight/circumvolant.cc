#include "sim/flight/circumvolant.h"

#include <cmath>

#include "slam/core/angles.h"
#include "slam/core/check.h"

namespace ptisim::sim {

bool CircumvolantOptions::Check() const {
  const double duration =
      speed_mps > 0.0 ? 2.0 * M_PI * radius_m * laps / speed_mps + ramp_s : duration_s;
  return radius_m > 0.0 && laps > 0.0 && ramp_s >= 0.0 && duration > 2.0 * ramp_s &&
         altitude_amplitude_m >= 0.0 && altitude_cycles_per_lap >= 0.0 &&
         std::abs(pitch_deg) <= 90.0;
}

CircumvolantMotion::CircumvolantMotion(const CircumvolantOptions& options)
    : options_(options) {
  PTISIM_CHECK(options_.Check());
  length_m_ = 2.0 * M_PI * options_.radius_m * options_.laps;
  const double duration =
      options_.speed_mps > 0.0
          ? RampedDurationForSpeed(length_m_, options_.speed_mps, options_.ramp_s)
          : options_.duration_s;
  profile_ = RampedProfile(length_m_, duration, options_.ramp_s);
}

PlannedState CircumvolantMotion::At(double t_s) const {
  const CircumvolantOptions& o = options_;
  const Scalar2 s = profile_.At(t_s);  // arc length, m
  const double sign = o.clockwise ? -1.0 : 1.0;
  // Angle about the centre and its derivatives (chain rule through s(t)).
  const double phi = o.start_angle_deg * kDegToRad + sign * s.v / o.radius_m;
  const double dphi = sign * s.d1 / o.radius_m, ddphi = sign * s.d2 / o.radius_m;
  const Eigen::Vector2d radial(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d tangent(-radial.y(), radial.x());

  // Altitude as a function of progress u = s / L in [0, 1].
  const double u = s.v / length_m_, du = s.d1 / length_m_, ddu = s.d2 / length_m_;
  const double w = 2.0 * M_PI * o.altitude_cycles_per_lap * o.laps;  // rad per unit u
  const double rise = o.altitude_end_m - o.altitude_m;
  const double a = o.altitude_amplitude_m;
  const double z = o.altitude_m + rise * u + a * std::sin(w * u);
  const double dz_du = rise + a * w * std::cos(w * u);
  const double ddz_du = -a * w * w * std::sin(w * u);

  PlannedState out;
  out.position << o.centre + o.radius_m * radial, z;
  out.velocity << o.radius_m * dphi * tangent, dz_du * du;
  out.acceleration << o.radius_m * (ddphi * tangent - dphi * dphi * radial),
      ddz_du * du * du + dz_du * ddu;
  if (o.gimbal_look_at) {
    out.attitude = LookAtAttitude(out.position, out.velocity, o.look_at);
  } else {
    // Face the centre: yaw = phi + pi, turning with the orbit.
    out.attitude.yaw = {phi + M_PI, dphi, ddphi};
    out.attitude.pitch = {o.pitch_deg * kDegToRad, 0.0, 0.0};
  }
  return out;
}

}  // namespace ptisim::sim
