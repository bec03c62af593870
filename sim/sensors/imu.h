#pragma once
// A simulated IMU rigidly mounted with the camera: gyroscope and
// accelerometer samples from the trajectory's exact motion, with seeded white
// noise and bias random walks. Written in EuRoC's imu0 layout (sensor.yaml,
// data.csv) and as a Kalibr imu.yaml by the sequence writer.
//
// Frames: the IMU frame S is the camera frame C moved by imu_from_cam
// (EuRoC's T_BS of cam0 is imu_from_cam: the body frame B is the IMU). The
// gyroscope measures the angular velocity of S in S axes; the accelerometer
// the specific force f = R_WS^T (a_S - g), a_S the acceleration of the IMU's
// origin in the world (ENU), g = (0, 0, -kGravity).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/flight/trajectory.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::sim {

// Standard gravity, m/s^2 (the value ORB-SLAM3 and Kalibr use).
constexpr double kGravity = 9.81;

// Continuous-time noise of the IMU, as Kalibr and EuRoC's sensor.yaml give it.
// Defaults: a consumer MEMS IMU of the kind small UAVs carry (datasheet
// densities of the Bosch BMI088 class; random walks as EuRoC's ADIS16448).
struct ImuNoise {
  double gyro_noise_density = 2.4e-4;   // rad/s/sqrt(Hz) (0.014 deg/s/sqrt(Hz))
  double gyro_random_walk = 1.9393e-5;  // rad/s^2/sqrt(Hz)
  double accel_noise_density = 1.8e-3;  // m/s^2/sqrt(Hz) (185 micro-g/sqrt(Hz))
  double accel_random_walk = 3.0e-3;    // m/s^3/sqrt(Hz)
  // All zero: exact measurements.
  static ImuNoise None() { return {0.0, 0.0, 0.0, 0.0}; }
};

struct ImuOptions {
  double rate_hz = 200.0;  // samples per second
  ImuNoise noise;
  slam::Rigid3d imu_from_cam;  // mounting (identity: the IMU at the camera, same axes)
  uint64_t seed = 1;           // noise and bias draws
  bool Check() const;          // rate in (0, 100000], densities finite and >= 0
};

// One IMU sample.
struct ImuSample {
  slam::TimestampNs t_ns = 0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // measured, S axes
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // measured specific force
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   // true bias in the sample
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  // true bias in the sample
};

// The camera's exact motion at a time in seconds (Trajectory::Evaluate).
using MotionSource = std::function<MotionState(double t_s)>;

// Samples at t = k / rate_hz for k = 0, 1, ... while t <= duration_s. Biases
// start at zero and walk; white noise of sigma density * sqrt(rate_hz) is
// added per axis. The same options and motion give the same samples.
std::vector<ImuSample> SimulateImu(const MotionSource& motion, double duration_s,
                                   const ImuOptions& options);
std::vector<ImuSample> SimulateImu(const Trajectory& trajectory,
                                   const ImuOptions& options);

// EuRoC's mav0/imu0/data.csv text.
std::string ImuCsv(const std::vector<ImuSample>& samples);
// EuRoC's mav0/imu0/sensor.yaml text (T_BS identity: the body is the IMU).
std::string EurocImuSensorYaml(const ImuOptions& options);
// Kalibr's imu.yaml text (topic /imu0).
std::string KalibrImuYaml(const ImuOptions& options);

}  // namespace ptisim::sim
