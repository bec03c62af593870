#pragma once
// A simulated GNSS receiver on the UAV: fixes at a few hertz of the antenna,
// which sits a lever arm above the camera, with the error of a receiver
// profile (seeded). `rtk` is centimetre-level; `civilian` is what the paper
// saw of its airborne GPS (Section 4.3): metres of error that are almost all
// one offset, with a slow drift and little noise (S.D. about 0.2 m).
//
// Error model per ENU axis: a constant offset drawn once, plus a first-order
// Gauss-Markov process (sigma, correlation time; stationary from the start),
// plus white noise.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/sensors/imu.h"
#include "slam/core/geodetic.h"
#include "slam/core/gnss.h"
#include "slam/core/time.h"

namespace ptisim::sim {

struct GnssProfile {
  std::string name;                         // "rtk", "civilian", "none"
  Eigen::Vector3d offset_sigma_m{0, 0, 0};  // constant offset, per axis (E, N, U)
  Eigen::Vector3d drift_sigma_m{0, 0, 0};   // Gauss-Markov sigma, per axis
  double drift_time_s = 60.0;               // Gauss-Markov correlation time
  Eigen::Vector3d noise_sigma_m{0, 0, 0};   // white noise, per axis
  // The 1-sigma accuracy the receiver reports (gnss.csv), horizontal and vertical.
  double reported_horizontal_m = 0.0;
  double reported_vertical_m = 0.0;
  bool enabled() const { return name != "none"; }

  // The profile of that name; InputError naming `flag` for an unknown one.
  static GnssProfile Named(const std::string& name, const std::string& flag = "--gnss");
};

// Names of the profiles, for help texts: "rtk, civilian or none".
std::vector<std::string> GnssProfileNames();

struct GnssOptions {
  GnssProfile profile = GnssProfile::Named("civilian");
  double rate_hz = 5.0;
  // Antenna above the camera, world up, metres (the airframe is taken level).
  double antenna_above_camera_m = 0.15;
  uint64_t seed = 1;
};

using slam::GnssFix;

// Fixes at t = k / rate_hz while t <= duration_s; empty for profile none.
std::vector<GnssFix> SimulateGnss(const MotionSource& motion, double duration_s,
                                  const GnssOptions& options, const slam::EnuFrame& enu);

// The antenna's offset from the camera centre, world ENU (straight up: the
// airframe is taken level).
Eigen::Vector3d AntennaLeverArm(const GnssOptions& options);
// The antenna's true position at a motion state (camera centre + lever arm).
Eigen::Vector3d AntennaPosition(const MotionState& state, const GnssOptions& options);

}  // namespace ptisim::sim
