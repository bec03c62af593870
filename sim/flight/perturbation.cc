#include "sim/flight/perturbation.h"

#include <cmath>

#include "sim/flight/messages.h"
#include "slam/core/angles.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

using flight_internal::Num;

// Peak of d/ds sin^4(pi s) over [0, 1]: 4 pi sin^3 cos at s = 1/3.
const double kSin4PeakSlope = 4.0 * M_PI * std::pow(std::sqrt(3.0) / 2.0, 3) * 0.5;

// Angle (rad) of a burst whose peak rate is `peak_rate` rad/s.
Scalar2 BurstAngle(double t_s, double start_s, double duration_s, double peak_rate) {
  const double s = (t_s - start_s) / duration_s;
  if (s <= 0.0 || s >= 1.0 || peak_rate == 0.0) return {};
  const double amplitude = peak_rate * duration_s / kSin4PeakSlope;
  const double x = M_PI * s, sn = std::sin(x), cs = std::cos(x);
  const double k = M_PI / duration_s;  // dx/dt
  return {amplitude * sn * sn * sn * sn, amplitude * 4.0 * sn * sn * sn * cs * k,
          amplitude * 4.0 * sn * sn * (3.0 * cs * cs - sn * sn) * k * k};
}

bool ValidBand(const JitterOptions& j) {
  return j.position_sigma_m >= 0.0 && j.rotation_sigma_deg >= 0.0 && j.min_hz > 0.0 &&
         j.max_hz >= j.min_hz && j.terms >= 1;
}

void MakeNoise(const JitterOptions& j, uint64_t seed, uint64_t tag, SineSum position[3],
               SineSum rotation[3]) {
  if (!j.enabled()) return;
  for (int axis = 0; axis < 3; ++axis) {
    position[axis] = SineSum(j.position_sigma_m, j.min_hz, j.max_hz, j.terms,
                             slam::HashCombine(seed, tag + axis));
    rotation[axis] = SineSum(j.rotation_sigma_deg * kDegToRad, j.min_hz, j.max_hz,
                             j.terms, slam::HashCombine(seed, tag + 10 + axis));
  }
}

Scalar2 Eval(const SineSum& s, double t) { return s.empty() ? Scalar2{} : s.At(t); }

}  // namespace

bool JitterOptions::Check() const { return ValidBand(*this) && terms <= 64; }

bool WindOptions::Check() const {
  return drift_mps.allFinite() && ramp_s >= 0.0 && gust_m >= 0.0 && gust_period_s > 0.0;
}

bool PerturbationOptions::Check() const {
  for (const RotationBurst& b : bursts) {
    if (b.duration_s <= 0.0 || b.start_s < 0.0) return false;
  }
  const RandomBursts& r = random_bursts;
  return r.count >= 0 && r.duration_s > 0.0 && r.margin_s >= 0.0 && jitter.Check() &&
         tremor.Check() && wind.Check();
}

Perturbations::Perturbations(const PerturbationOptions& o, uint64_t seed,
                             double duration_s)
    : bursts_(o.bursts), wind_(o.wind) {
  for (const RotationBurst& b : bursts_) {
    if (b.start_s < 0.0 || b.start_s + b.duration_s > duration_s + 1e-9) {
      throw slam::InputError(
          b.where, "burst [" + Num(b.start_s) + ", " + Num(b.start_s + b.duration_s) +
                       "] s is outside the plan's 0 .. " + Num(duration_s) + " s");
    }
  }
  const RandomBursts& r = o.random_bursts;
  if (r.count > 0) {
    const double slot = (duration_s - 2.0 * r.margin_s) / r.count;
    if (slot < r.duration_s) {
      throw slam::InputError(r.where,
                             std::to_string(r.count) + " bursts of " + Num(r.duration_s) +
                                 " s do not fit in the plan's " + Num(duration_s) + " s");
    }
    slam::Rng rng(slam::HashCombine(seed, 0xB0257));
    for (int k = 0; k < r.count; ++k) {
      RotationBurst b;
      b.duration_s = r.duration_s;
      b.start_s = r.margin_s + k * slot + rng.Uniform() * (slot - r.duration_s);
      b.yaw_rate_dps = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * r.yaw_rate_dps;
      b.pitch_rate_dps = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * r.pitch_rate_dps;
      b.where = r.where;
      bursts_.push_back(b);
    }
  }
  MakeNoise(o.jitter, seed, 0x100, position_, rotation_);
  MakeNoise(o.tremor, seed, 0x200, tremor_position_, tremor_rotation_);
  if (o.wind.gust_m > 0.0) {
    const double f = 1.0 / o.wind.gust_period_s;
    for (int axis = 0; axis < 2; ++axis) {
      gust_[axis] = SineSum(o.wind.gust_m, 0.5 * f, 1.5 * f, 4,
                            slam::HashCombine(seed, 0x300 + axis));
    }
  }
}

void Perturbations::PositionOffset(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v,
                                   Eigen::Vector3d* a) const {
  p->setZero();
  v->setZero();
  a->setZero();
  for (int axis = 0; axis < 3; ++axis) {
    const Scalar2 s = Eval(position_[axis], t_s) + Eval(tremor_position_[axis], t_s) +
                      (axis < 2 ? Eval(gust_[axis], t_s) : Scalar2{});
    (*p)[axis] = s.v;
    (*v)[axis] = s.d1;
    (*a)[axis] = s.d2;
  }
  // Drift: speed builds up along SmoothStep5, so the offset is its integral.
  const Eigen::Vector3d& drift = wind_.drift_mps;
  if (drift.isZero()) return;
  const double ramp = wind_.ramp_s;
  if (ramp > 0.0 && t_s < ramp) {
    const double u = std::max(t_s, 0.0) / ramp;
    const Scalar2 s = SmoothStep5(u);
    *p += drift * (ramp * SmoothStep5Integral(u));
    *v += drift * s.v;
    *a += drift * (s.d1 / ramp);
  } else {
    *p += drift * (t_s - 0.5 * ramp);
    *v += drift;
  }
}

void Perturbations::AttitudeOffset(double t_s, Scalar2* yaw, Scalar2* pitch) const {
  *yaw = Scalar2{};
  *pitch = Scalar2{};
  for (const RotationBurst& b : bursts_) {
    *yaw = *yaw + BurstAngle(t_s, b.start_s, b.duration_s, b.yaw_rate_dps * kDegToRad);
    *pitch =
        *pitch + BurstAngle(t_s, b.start_s, b.duration_s, b.pitch_rate_dps * kDegToRad);
  }
}

void Perturbations::CameraJitter(double t_s, Scalar2 out[3]) const {
  for (int axis = 0; axis < 3; ++axis) {
    out[axis] = Eval(rotation_[axis], t_s) + Eval(tremor_rotation_[axis], t_s);
  }
}

}  // namespace ptisim::sim
