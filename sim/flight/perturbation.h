#pragma once
// Disturbances added on top of any flight plan: rapid-rotation bursts
// (Section 4.6: "flight with occasional rapid rotation"), seeded smooth
// jitter of position and rotation, hand tremor, and wind (a slow drift with
// gusts). All are smooth closed-form functions of time, so the perturbed
// trajectory keeps exact, continuous derivatives.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/flight/profiles.h"
#include "slam/core/error.h"

namespace ptisim::sim {

// One rapid rotation: the camera swings away and back, the angle following
// A sin^4(pi s) for s in [0, 1] over the burst, so rates and accelerations
// are zero at both ends. The peak rate is the one given.
struct RotationBurst {
  double start_s = 0.0;         // when the burst begins, seconds from the plan start
  double duration_s = 1.0;      // length of the swing, seconds
  double yaw_rate_dps = 0.0;    // peak yaw rate about world +z, deg/s (sign: direction)
  double pitch_rate_dps = 0.0;  // peak pitch rate (positive: up first), deg/s
  slam::InputLocation where;    // where the plan file defines it (messages)
};

// Bursts at seeded random times, one per equal slot of the usable time.
struct RandomBursts {
  int count = 0;                // number of bursts; 0: none
  double duration_s = 0.8;      // each, seconds
  double yaw_rate_dps = 120.0;  // peak yaw rate, deg/s (sign drawn at random)
  double pitch_rate_dps = 0.0;  // peak pitch rate, deg/s (sign drawn at random)
  double margin_s = 2.0;        // no burst in the first and last margin_s seconds
  slam::InputLocation where;    // where the plan file defines them
};

// Smooth band-limited noise (sums of sinusoids with seeded phases).
struct JitterOptions {
  double position_sigma_m = 0.0;    // RMS per world axis, metres
  double rotation_sigma_deg = 0.0;  // RMS per camera axis, degrees
  double min_hz = 0.2;              // lowest frequency, Hz
  double max_hz = 2.0;              // highest frequency, Hz
  int terms = 6;                    // sinusoids per axis
  bool enabled() const { return position_sigma_m > 0.0 || rotation_sigma_deg > 0.0; }
  bool Check() const;  // ranges valid
};

// Wind: the aircraft drifts at a steady velocity (built up smoothly) and is
// pushed back and forth by gusts.
struct WindOptions {
  Eigen::Vector3d drift_mps = Eigen::Vector3d::Zero();  // steady drift, world ENU, m/s
  double ramp_s = 5.0;         // time for the drift to build up from rest, seconds
  double gust_m = 0.0;         // RMS gust displacement per horizontal axis, metres
  double gust_period_s = 6.0;  // typical gust period, seconds
  bool Check() const;          // ranges valid
};

// Everything added on top of a plan (flightplans/README.md: perturbations).
struct PerturbationOptions {
  std::vector<RotationBurst> bursts;  // at given times
  RandomBursts random_bursts;         // at seeded random times
  JitterOptions jitter;               // aircraft / gimbal jitter
  JitterOptions tremor;               // hand tremor (handheld plans), same model
  WindOptions wind;
  bool Check() const;  // ranges valid (times are checked against the plan later)
};

// The perturbations of one flight, fixed by (options, seed, duration).
class Perturbations {
 public:
  Perturbations() = default;
  // Places random bursts; throws slam::InputError (at the burst's location)
  // when a burst does not fit inside [0, duration_s].
  Perturbations(const PerturbationOptions& options, uint64_t seed, double duration_s);

  // Offset added to the camera position: value (m), velocity (m/s) and
  // acceleration (m/s^2), world ENU.
  void PositionOffset(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v,
                      Eigen::Vector3d* a) const;
  // Yaw and pitch added to the plan's attitude (bursts), radians and rad/s.
  void AttitudeOffset(double t_s, Scalar2* yaw, Scalar2* pitch) const;
  // Small rotations about the camera's x, y, z axes applied after the plan's
  // attitude (jitter and tremor), radians and rad/s.
  void CameraJitter(double t_s, Scalar2 out[3]) const;

  // Every burst of the flight with its time (given and random ones).
  const std::vector<RotationBurst>& bursts() const { return bursts_; }

 private:
  std::vector<RotationBurst> bursts_;
  SineSum position_[3];  // jitter + tremor, per world axis
  SineSum rotation_[3];  // jitter + tremor, per camera axis
  SineSum tremor_position_[3];
  SineSum tremor_rotation_[3];
  SineSum gust_[2];  // east, north
  WindOptions wind_;
};

}  // namespace ptisim::sim
