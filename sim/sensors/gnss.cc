#include "sim/sensors/gnss.h"

#include <cmath>
#include <cstdio>

#include "slam/core/error.h"
#include "slam/core/random.h"

namespace ptisim::sim {

GnssProfile GnssProfile::Named(const std::string& name, const std::string& flag) {
  GnssProfile p;
  p.name = name;
  if (name == "rtk") {
    // A fixed RTK solution: about 2 cm horizontal, 3 cm vertical.
    p.drift_sigma_m = {0.01, 0.01, 0.015};
    p.drift_time_s = 30.0;
    p.noise_sigma_m = {0.015, 0.015, 0.025};
    p.reported_horizontal_m = 0.02;
    p.reported_vertical_m = 0.03;
  } else if (name == "civilian") {
    // The paper's airborne GPS (Table 2): 1.5, 5.4 and 5.4 m of error that
    // barely moves (S.D. 0.2 m); aligned at the start, 0.38 m RMSE over the
    // flight. An offset of metres, a drift of decimetres over a minute.
    p.offset_sigma_m = {3.0, 3.0, 5.0};
    p.drift_sigma_m = {0.25, 0.25, 0.3};
    p.drift_time_s = 60.0;
    p.noise_sigma_m = {0.05, 0.05, 0.08};
    p.reported_horizontal_m = 2.5;
    p.reported_vertical_m = 5.0;
  } else if (name != "none") {
    throw slam::InputError(slam::InputLocation{flag, 0, 0, ""},
                           "'" + name + "' is not a GNSS profile; expected one of " +
                               slam::JoinChoices(GnssProfileNames()));
  }
  return p;
}

std::vector<std::string> GnssProfileNames() { return {"rtk", "civilian", "none"}; }

Eigen::Vector3d AntennaLeverArm(const GnssOptions& options) {
  return {0.0, 0.0, options.antenna_above_camera_m};
}

Eigen::Vector3d AntennaPosition(const MotionState& state, const GnssOptions& options) {
  return state.world_from_cam.translation + AntennaLeverArm(options);
}

std::vector<GnssFix> SimulateGnss(const MotionSource& motion, double duration_s,
                                  const GnssOptions& options, const slam::EnuFrame& enu) {
  const GnssProfile& p = options.profile;
  if (!p.enabled()) return {};
  slam::Rng rng(slam::HashCombine(options.seed, 0x474e5353));  // "GNSS"
  Eigen::Vector3d offset, drift;
  for (int a = 0; a < 3; ++a) offset[a] = rng.Normal(0.0, p.offset_sigma_m[a]);
  for (int a = 0; a < 3; ++a) drift[a] = rng.Normal(0.0, p.drift_sigma_m[a]);
  const double dt = 1.0 / options.rate_hz;
  // Exact discretisation of the Gauss-Markov process: x' = phi x + q w.
  const double phi = std::exp(-dt / p.drift_time_s);
  const double q = std::sqrt(1.0 - phi * phi);
  std::vector<GnssFix> fixes;
  for (int64_t k = 0;; ++k) {
    const slam::TimestampNs t_ns = static_cast<slam::TimestampNs>(
        std::llround(static_cast<double>(k) * 1e9 / options.rate_hz));
    const double t = slam::NsToSeconds(t_ns);
    if (t > duration_s) break;
    Eigen::Vector3d noise;
    for (int a = 0; a < 3; ++a) noise[a] = rng.Normal(0.0, p.noise_sigma_m[a]);
    GnssFix fix;
    fix.t_ns = t_ns;
    fix.enu_m = AntennaPosition(motion(t), options) + offset + drift + noise;
    fix.wgs84 = enu.ToWgs84(fix.enu_m);
    fix.accuracy_horizontal_m = p.reported_horizontal_m;
    fix.accuracy_vertical_m = p.reported_vertical_m;
    fixes.push_back(fix);
    for (int a = 0; a < 3; ++a)
      drift[a] = phi * drift[a] + q * rng.Normal(0.0, p.drift_sigma_m[a]);
  }
  return fixes;
}

}  // namespace ptisim::sim
