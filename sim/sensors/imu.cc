#include "sim/sensors/imu.h"

#include <cmath>
#include <cstdio>

#include "slam/core/check.h"
#include "slam/core/random.h"

namespace ptisim::sim {

bool ImuOptions::Check() const {
  const double values[] = {noise.gyro_noise_density, noise.gyro_random_walk,
                           noise.accel_noise_density, noise.accel_random_walk};
  for (const double v : values) {
    if (!(std::isfinite(v) && v >= 0.0)) return false;
  }
  return std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= 1e5;
}

namespace {

Eigen::Vector3d NormalVector(slam::Rng* rng, double sigma) {
  const double x = rng->Normal(0.0, sigma);
  const double y = rng->Normal(0.0, sigma);
  const double z = rng->Normal(0.0, sigma);
  return {x, y, z};
}

// Step of the central difference for the angular acceleration that moves the
// acceleration from the camera to the IMU's origin, seconds.
constexpr double kAngularStepS = 1e-4;

}  // namespace

std::vector<ImuSample> SimulateImu(const MotionSource& motion, double duration_s,
                                   const ImuOptions& options) {
  PTISIM_CHECK(options.Check()) << "invalid IMU options";
  const double dt = 1.0 / options.rate_hz;
  const ImuNoise& n = options.noise;
  // Discrete noise: white sigma = density * sqrt(rate); bias steps
  // random_walk * sqrt(dt).
  const double gyro_white = n.gyro_noise_density * std::sqrt(options.rate_hz);
  const double accel_white = n.accel_noise_density * std::sqrt(options.rate_hz);
  const double gyro_step = n.gyro_random_walk * std::sqrt(dt);
  const double accel_step = n.accel_random_walk * std::sqrt(dt);
  const slam::Rigid3d cam_from_imu = options.imu_from_cam.Inverse();
  const Eigen::Vector3d lever_cam = cam_from_imu.translation;  // IMU origin, camera axes
  const Eigen::Matrix3d r_cam_imu = cam_from_imu.rotation.toRotationMatrix();
  const Eigen::Vector3d gravity(0.0, 0.0, -kGravity);

  slam::Rng rng(slam::HashCombine(options.seed, 0x494d55));  // "IMU"
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  std::vector<ImuSample> samples;
  for (int64_t k = 0;; ++k) {
    const slam::TimestampNs t_ns = static_cast<slam::TimestampNs>(
        std::llround(static_cast<double>(k) * 1e9 / options.rate_hz));
    const double t = slam::NsToSeconds(t_ns);
    if (t > duration_s) break;
    const MotionState s = motion(t);
    const Eigen::Matrix3d r_world_cam = s.world_from_cam.rotation.toRotationMatrix();
    const Eigen::Matrix3d r_world_imu = r_world_cam * r_cam_imu;
    const Eigen::Vector3d& w = s.angular_velocity_radps;  // world axes
    // The IMU's origin is r = R_WC * lever from the camera: its acceleration
    // adds alpha x r + w x (w x r).
    Eigen::Vector3d accel_world = s.acceleration_mps2;
    if (!lever_cam.isZero()) {
      const double t0 = std::max(0.0, t - kAngularStepS);
      const double t1 = std::min(duration_s, t + kAngularStepS);
      const Eigen::Vector3d alpha =
          (motion(t1).angular_velocity_radps - motion(t0).angular_velocity_radps) /
          (t1 - t0);
      const Eigen::Vector3d r = r_world_cam * lever_cam;
      accel_world += alpha.cross(r) + w.cross(w.cross(r));
    }
    ImuSample sample;
    sample.t_ns = t_ns;
    sample.gyro_bias = gyro_bias;
    sample.accel_bias = accel_bias;
    sample.gyro_radps =
        r_world_imu.transpose() * w + gyro_bias + NormalVector(&rng, gyro_white);
    sample.accel_mps2 = r_world_imu.transpose() * (accel_world - gravity) + accel_bias +
                        NormalVector(&rng, accel_white);
    samples.push_back(sample);
    gyro_bias += NormalVector(&rng, gyro_step);
    accel_bias += NormalVector(&rng, accel_step);
  }
  return samples;
}

std::vector<ImuSample> SimulateImu(const Trajectory& trajectory,
                                   const ImuOptions& options) {
  return SimulateImu([&trajectory](double t) { return trajectory.Evaluate(t); },
                     trajectory.duration_s(), options);
}

std::string ImuCsv(const std::vector<ImuSample>& samples) {
  std::string text =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  text.reserve(text.size() + samples.size() * 120);
  char line[256];
  for (const ImuSample& s : samples) {
    std::snprintf(line, sizeof(line), "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                  static_cast<long long>(s.t_ns), s.gyro_radps.x(), s.gyro_radps.y(),
                  s.gyro_radps.z(), s.accel_mps2.x(), s.accel_mps2.y(), s.accel_mps2.z());
    text += line;
  }
  return text;
}

std::string EurocImuSensorYaml(const ImuOptions& o) {
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "%%YAML:1.0\n"
                "# Written by PTI-Sim: the simulated IMU. The body frame is the IMU, so\n"
                "# T_BS is identity here; cam0/sensor.yaml's T_BS is imu_from_cam.\n"
                "sensor_type: imu\ncomment: PTI-Sim simulated MEMS IMU\n"
                "T_BS:\n  cols: 4\n  rows: 4\n"
                "  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,\n"
                "         0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n"
                "rate_hz: %.9g\n"
                "gyroscope_noise_density: %.9g     # rad/s/sqrt(Hz)\n"
                "gyroscope_random_walk: %.9g       # rad/s^2/sqrt(Hz)\n"
                "accelerometer_noise_density: %.9g # m/s^2/sqrt(Hz)\n"
                "accelerometer_random_walk: %.9g   # m/s^3/sqrt(Hz)\n",
                o.rate_hz, o.noise.gyro_noise_density, o.noise.gyro_random_walk,
                o.noise.accel_noise_density, o.noise.accel_random_walk);
  return buf;
}

std::string KalibrImuYaml(const ImuOptions& o) {
  char buf[1024];
  std::snprintf(
      buf, sizeof(buf),
      "# Kalibr IMU noise model, written by PTI-Sim (continuous-time densities)\n"
      "rostopic: /imu0\n"
      "update_rate: %.9g\n"
      "accelerometer_noise_density: %.9g\n"
      "accelerometer_random_walk: %.9g\n"
      "gyroscope_noise_density: %.9g\n"
      "gyroscope_random_walk: %.9g\n",
      o.rate_hz, o.noise.accel_noise_density, o.noise.accel_random_walk,
      o.noise.gyro_noise_density, o.noise.gyro_random_walk);
  return buf;
}

}  // namespace ptisim::sim
