#pragma once
// Smooth scalar functions of time with exact derivatives: the building
// blocks of every flight plan (speed ramps, minimum-jerk transits, band-
// limited noise). Everything here is C1 in acceleration or better, so the
// trajectories built from it have continuous position, velocity and
// acceleration.

#include <cstdint>
#include <vector>

namespace ptisim::sim {

// A value with its first and second time derivatives (units of the value,
// per second, per second squared).
struct Scalar2 {
  double v = 0.0;   // value
  double d1 = 0.0;  // first derivative
  double d2 = 0.0;  // second derivative

  Scalar2 operator+(const Scalar2& o) const { return {v + o.v, d1 + o.d1, d2 + o.d2}; }
  Scalar2 operator*(double s) const { return {v * s, d1 * s, d2 * s}; }
};

// Product rule: derivatives of a(t) * b(t).
inline Scalar2 Product(const Scalar2& a, const Scalar2& b) {
  return {a.v * b.v, a.d1 * b.v + a.v * b.d1,
          a.d2 * b.v + 2.0 * a.d1 * b.d1 + a.v * b.d2};
}

// Quintic smoothstep s(u) = 10u^3 - 15u^4 + 6u^5 (the minimum-jerk profile):
// 0 -> 1 on [0, 1] with zero first and second derivative at both ends;
// constant outside. Derivatives are with respect to u.
Scalar2 SmoothStep5(double u);

// Integral of SmoothStep5 from 0 to u (u in [0, 1]): u^6 - 3u^5 + 2.5u^4.
double SmoothStep5Integral(double u);

// Minimum-jerk move from 0 to 1 over `duration_s`, evaluated at t_s (clamped
// outside [0, duration_s]). Derivatives are per second.
Scalar2 MinimumJerk(double t_s, double duration_s);

// Distance travelled along a path of `length` (any unit) in `duration_s`,
// at constant cruise speed between a start ramp and a stop ramp of `ramp_s`
// each, in which the speed follows SmoothStep5 (speed and acceleration are
// continuous; the vehicle starts and ends at rest when ramp_s > 0).
class RampedProfile {
 public:
  RampedProfile() = default;
  // Requires duration_s > 2 ramp_s >= 0 and length >= 0.
  RampedProfile(double length, double duration_s, double ramp_s);
  // Distance, speed and acceleration at t_s (clamped to [0, duration]).
  Scalar2 At(double t_s) const;
  double cruise_speed() const { return speed_; }  // length units per second
  double duration_s() const { return duration_s_; }

 private:
  double length_ = 0.0;
  double duration_s_ = 1.0;
  double ramp_s_ = 0.0;
  double speed_ = 0.0;
};

// Cruise speed and duration for a RampedProfile that covers `length` at
// `speed` (per second) with ramps of `ramp_s`: duration = length/speed + ramp.
double RampedDurationForSpeed(double length, double speed, double ramp_s);

// Smooth band-limited noise: a sum of sinusoids with frequencies spread over
// [min_hz, max_hz] and phases drawn from a seed. Its RMS over long times is
// `sigma`; all derivatives exist and are exact.
class SineSum {
 public:
  SineSum() = default;
  // `terms` >= 1 sinusoids; frequencies are stratified in the band and
  // jittered from the seed, so the same seed gives the same function.
  SineSum(double sigma, double min_hz, double max_hz, int terms, uint64_t seed);
  Scalar2 At(double t_s) const;
  bool empty() const { return amplitude_.empty(); }

 private:
  std::vector<double> amplitude_;  // per term, value units
  std::vector<double> omega_;      // per term, rad/s
  std::vector<double> phase_;      // per term, rad
};

}  // namespace ptisim::sim
