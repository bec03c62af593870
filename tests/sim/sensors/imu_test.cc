// The simulated IMU against the trajectory it flies: noiseless gyroscope and
// accelerometer samples integrate back to the true motion, and the noise of a
// long static record has the configured densities (Allan deviation).

#include "sim/sensors/imu.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sim/flight/flight_plan.h"
#include "tests/testing/still_motion.h"

namespace ptisim::sim {
namespace {

// The default orbit with gimbal bursts and jitter: fast rotations.
constexpr const char* kOrbit = R"(type: circumvolant
radius_m: 3.0
altitude_m: 1.7
duration_s: 20
ramp_s: 3
start_angle_deg: -90
gimbal: {look_at: [0.0, 0.0, 1.35]}
perturbations:
  bursts:
    - {start_s: 8.0, duration_s: 0.8, yaw_rate_dps: 150, pitch_rate_dps: -60}
  jitter: {position_sigma_m: 0.005, rotation_sigma_deg: 0.1}
)";

Trajectory Orbit() {
  FlightContext context;
  context.seed = 3;
  return BuildTrajectory(ParseFlightPlan(kOrbit, "test.yaml"), context);
}

Eigen::Quaterniond Exp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

// A mounting that is not the identity, so that the lever arm and the axes
// are exercised: 5 cm right of and 2 cm behind the camera, turned 90 deg.
slam::Rigid3d Mounting() {
  const slam::Rigid3d cam_from_imu(
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d(0, 0, 1))),
      Eigen::Vector3d(0.05, 0.0, -0.02));
  return cam_from_imu.Inverse();
}

// The orbit flown by an exact IMU in that mounting.
struct NoiselessOrbit {
  Trajectory trajectory = Orbit();
  slam::Rigid3d cam_from_imu = Mounting().Inverse();
  std::vector<ImuSample> imu;
  NoiselessOrbit() {
    ImuOptions o;
    o.noise = ImuNoise::None();
    o.imu_from_cam = Mounting();
    imu = SimulateImu(trajectory, o);
  }
};

TEST(Imu, NoiselessGyroIntegratesToTheTrueRotationBetweenFrames) {
  const NoiselessOrbit orbit;
  const Trajectory& tr = orbit.trajectory;
  const std::vector<ImuSample>& imu = orbit.imu;
  const slam::Rigid3d& cam_from_imu = orbit.cam_from_imu;
  // Frames every 0.05 s = 10 samples; the world_from_imu rotation of the
  // truth against the gyro's, integrated with the midpoint rule.
  double worst = 0.0;
  for (size_t k0 = 0; k0 + 10 < imu.size(); k0 += 10) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // imu(t0)_from_imu(t)
    for (size_t k = k0; k < k0 + 10; ++k) {
      const double dt = slam::NsToSeconds(imu[k + 1].t_ns - imu[k].t_ns);
      q = q * Exp(0.5 * (imu[k].gyro_radps + imu[k + 1].gyro_radps) * dt);
    }
    const auto world_from_imu = [&](size_t k) {
      return (tr.EvaluateNs(imu[k].t_ns).world_from_cam * cam_from_imu).rotation;
    };
    const Eigen::Quaterniond truth =
        world_from_imu(k0).conjugate() * world_from_imu(k0 + 10);
    worst = std::max(worst, truth.angularDistance(q));
  }
  std::printf("  worst rotation error over a frame interval: %.2e rad\n", worst);
  EXPECT_LT(worst, 1e-4);
}

TEST(Imu, NoiselessAccelerometerIntegratesToTheTruePositionOverOneSecond) {
  const NoiselessOrbit orbit;
  const Trajectory& tr = orbit.trajectory;
  const std::vector<ImuSample>& imu = orbit.imu;
  const slam::Rigid3d& cam_from_imu = orbit.cam_from_imu;
  const auto world_from_imu = [&](const ImuSample& s) {
    return tr.EvaluateNs(s.t_ns).world_from_cam * cam_from_imu;
  };
  // The IMU's velocity: the camera's plus w x r.
  const auto velocity = [&](const ImuSample& s) {
    const MotionState m = tr.EvaluateNs(s.t_ns);
    const Eigen::Vector3d r = m.world_from_cam.rotation * cam_from_imu.translation;
    return Eigen::Vector3d(m.velocity_mps + m.angular_velocity_radps.cross(r));
  };
  const Eigen::Vector3d g(0, 0, -kGravity);
  double worst = 0.0;
  // One-second windows across the flight (the burst at 8 s among them).
  for (size_t k0 = 0; k0 + 200 < imu.size(); k0 += 200) {
    Eigen::Vector3d p = world_from_imu(imu[k0]).translation, v = velocity(imu[k0]);
    for (size_t k = k0; k < k0 + 200; ++k) {
      const double dt = slam::NsToSeconds(imu[k + 1].t_ns - imu[k].t_ns);
      const Eigen::Vector3d a0 = world_from_imu(imu[k]).rotation * imu[k].accel_mps2 + g;
      const Eigen::Vector3d a1 =
          world_from_imu(imu[k + 1]).rotation * imu[k + 1].accel_mps2 + g;
      // Trapezoid for v; for p, the exact integral of a linear acceleration.
      p += v * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
      v += 0.5 * (a0 + a1) * dt;
    }
    worst = std::max(worst, (p - world_from_imu(imu[k0 + 200]).translation).norm());
  }
  std::printf("  worst position error after 1 s: %.2e m\n", worst);
  EXPECT_LT(worst, 1e-3);
}

// Overlapping Allan deviation of a rate record at cluster time m * dt.
double AllanDeviation(const std::vector<double>& rate, double dt, size_t m) {
  std::vector<double> theta(rate.size() + 1, 0.0);
  for (size_t i = 0; i < rate.size(); ++i) theta[i + 1] = theta[i] + rate[i] * dt;
  const double tau = static_cast<double>(m) * dt;
  double sum = 0.0;
  const size_t n = theta.size() - 2 * m;
  for (size_t k = 0; k < n; ++k) {
    const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
    sum += d * d;
  }
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(n)));
}

// Samples of an IMU at rest, level, for `seconds`.
std::vector<ImuSample> StaticRecord(const ImuNoise& noise, double seconds) {
  ImuOptions o;
  o.noise = noise;
  o.seed = 17;
  return SimulateImu(testing::AtRest, seconds, o);
}

// Axis `axis` of the gyro (0-2) or the accelerometer (3-5) of every sample.
std::vector<double> Channel(const std::vector<ImuSample>& samples, int axis) {
  std::vector<double> v;
  v.reserve(samples.size());
  for (const ImuSample& s : samples) {
    v.push_back(axis < 3 ? s.gyro_radps[axis] : s.accel_mps2[axis - 3]);
  }
  return v;
}

TEST(Imu, AllanDeviationOfAStaticRecordGivesTheConfiguredDensities) {
  const ImuNoise defaults;
  const double dt = 1.0 / ImuOptions{}.rate_hz;
  // White noise: sigma(tau) = N / sqrt(tau); the random walk is negligible
  // at tau = 0.1 s.
  const std::vector<ImuSample> white = StaticRecord(defaults, 600.0);
  // Random walk alone: sigma(tau) = K sqrt(tau / 3).
  ImuNoise walk_only = defaults;
  walk_only.gyro_noise_density = walk_only.accel_noise_density = 0.0;
  const std::vector<ImuSample> walk = StaticRecord(walk_only, 3000.0);
  for (int axis = 0; axis < 6; ++axis) {
    const double n_true =
        axis < 3 ? defaults.gyro_noise_density : defaults.accel_noise_density;
    const double k_true =
        axis < 3 ? defaults.gyro_random_walk : defaults.accel_random_walk;
    const double n = AllanDeviation(Channel(white, axis), dt, 20) * std::sqrt(0.1);
    const double k = AllanDeviation(Channel(walk, axis), dt, 200) / std::sqrt(1.0 / 3.0);
    std::printf(
        "  axis %d: noise density %.4g (configured %.4g), random walk %.4g (%.4g)\n",
        axis, n, n_true, k, k_true);
    EXPECT_NEAR(n / n_true, 1.0, 0.10) << "axis " << axis;
    EXPECT_NEAR(k / k_true, 1.0, 0.10) << "axis " << axis;
  }
}

TEST(Imu, AtRestTheAccelerometerReadsGravityUpAndTheSameSeedRepeats) {
  const std::vector<ImuSample> a = StaticRecord(ImuNoise::None(), 1.0);
  ASSERT_EQ(a.size(), 201u);  // t = 0 ... 1 s at 200 Hz
  EXPECT_NEAR(a[0].accel_mps2.z(), kGravity, 1e-12);
  EXPECT_NEAR(a[0].gyro_radps.norm(), 0.0, 1e-12);
  const std::vector<ImuSample> b = StaticRecord(ImuNoise{}, 1.0);
  const std::vector<ImuSample> c = StaticRecord(ImuNoise{}, 1.0);
  EXPECT_EQ(ImuCsv(b), ImuCsv(c));
  EXPECT_NE(ImuCsv(a), ImuCsv(b));
}

}  // namespace
}  // namespace ptisim::sim
