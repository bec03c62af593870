#include "sim/flight/profiles.h"

#include <algorithm>
#include <cmath>

#include "slam/core/check.h"
#include "slam/core/random.h"

namespace ptisim::sim {

Scalar2 SmoothStep5(double u) {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double u2 = u * u, u3 = u2 * u;
  return {u3 * (10.0 - 15.0 * u + 6.0 * u2), 30.0 * u2 * (1.0 - 2.0 * u + u2),
          60.0 * u * (1.0 - 3.0 * u + 2.0 * u2)};
}

double SmoothStep5Integral(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double u4 = u * u * u * u;
  return u4 * (2.5 - 3.0 * u + u * u);
}

Scalar2 MinimumJerk(double t_s, double duration_s) {
  PTISIM_CHECK(duration_s > 0.0);
  const Scalar2 s = SmoothStep5(t_s / duration_s);
  return {s.v, s.d1 / duration_s, s.d2 / (duration_s * duration_s)};
}

RampedProfile::RampedProfile(double length, double duration_s, double ramp_s)
    : length_(length), duration_s_(duration_s), ramp_s_(ramp_s) {
  PTISIM_CHECK(length >= 0.0 && ramp_s >= 0.0 && duration_s > 2.0 * ramp_s)
      << length << " " << duration_s << " " << ramp_s;
  // Each ramp covers half the distance cruising would (integral of s = 1/2).
  speed_ = length / (duration_s - ramp_s);
}

Scalar2 RampedProfile::At(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  if (ramp_s_ > 0.0 && t < ramp_s_) {
    const double u = t / ramp_s_;
    const Scalar2 s = SmoothStep5(u);
    return {speed_ * ramp_s_ * SmoothStep5Integral(u), speed_ * s.v,
            speed_ * s.d1 / ramp_s_};
  }
  if (ramp_s_ > 0.0 && t > duration_s_ - ramp_s_) {
    const double u = (duration_s_ - t) / ramp_s_;  // mirror of the start ramp
    const Scalar2 s = SmoothStep5(u);
    return {length_ - speed_ * ramp_s_ * SmoothStep5Integral(u), speed_ * s.v,
            -speed_ * s.d1 / ramp_s_};
  }
  return {speed_ * (t - 0.5 * ramp_s_), speed_, 0.0};
}

double RampedDurationForSpeed(double length, double speed, double ramp_s) {
  PTISIM_CHECK(speed > 0.0);
  return length / speed + ramp_s;
}

SineSum::SineSum(double sigma, double min_hz, double max_hz, int terms, uint64_t seed) {
  PTISIM_CHECK(terms >= 1 && min_hz > 0.0 && max_hz >= min_hz && sigma >= 0.0);
  if (sigma == 0.0) return;
  slam::Rng rng(seed);
  // Each sinusoid has RMS a / sqrt(2); independent phases add in power.
  const double a = sigma * std::sqrt(2.0 / terms);
  for (int k = 0; k < terms; ++k) {
    const double f = min_hz + (max_hz - min_hz) * (k + rng.Uniform()) / terms;
    amplitude_.push_back(a);
    omega_.push_back(2.0 * M_PI * f);
    phase_.push_back(2.0 * M_PI * rng.Uniform());
  }
}

Scalar2 SineSum::At(double t_s) const {
  Scalar2 out;
  for (size_t k = 0; k < amplitude_.size(); ++k) {
    const double arg = omega_[k] * t_s + phase_[k];
    const double s = std::sin(arg), c = std::cos(arg);
    const double a = amplitude_[k], w = omega_[k];
    out.v += a * s;
    out.d1 += a * w * c;
    out.d2 -= a * w * w * s;
  }
  return out;
}

}  // namespace ptisim::sim
