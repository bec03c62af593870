// Exact derivatives of every plan type (with and without perturbations)
// against finite differences, geometry of the orbit and the sweep, frame
// timing and determinism.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim/flight/attitude.h"
#include "sim/flight/flight_plan.h"
#include "slam/core/transform.h"

namespace ptisim::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Trajectory FromText(const std::string& text, uint64_t seed = 1) {
  FlightContext context;
  context.seed = seed;
  return BuildTrajectory(ParseFlightPlan(text, "test.yaml"), context);
}

// World angular velocity from two rotations 2h apart (central difference).
Eigen::Vector3d OmegaFd(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                        double h) {
  const Eigen::AngleAxisd d(b * a.conjugate());
  return d.axis() * d.angle() / (2.0 * h);
}

// Compares velocity, acceleration and angular velocity with central
// differences of poses (and of velocity) at n times spread over the plan.
void ExpectExactDerivatives(const Trajectory& tr, int n = 601) {
  const double h = 1e-5, duration = tr.duration_s();
  double max_v = 0.0, max_a = 0.0, max_w = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = h + (duration - 2.0 * h) * i / (n - 1);
    const MotionState s = tr.Evaluate(t);
    const MotionState a = tr.Evaluate(t - h), b = tr.Evaluate(t + h);
    const Eigen::Vector3d v_fd =
        (b.world_from_cam.translation - a.world_from_cam.translation) / (2.0 * h);
    const Eigen::Vector3d a_fd = (b.velocity_mps - a.velocity_mps) / (2.0 * h);
    const Eigen::Vector3d w_fd =
        OmegaFd(a.world_from_cam.rotation, b.world_from_cam.rotation, h);
    max_v = std::max(max_v, (v_fd - s.velocity_mps).norm());
    max_a = std::max(max_a, (a_fd - s.acceleration_mps2).norm());
    max_w = std::max(max_w, (w_fd - s.angular_velocity_radps).norm());
  }
  std::printf(
      "  %s: max |error| velocity %.1e m/s, acceleration %.1e m/s^2, angular %.1e "
      "rad/s\n",
      tr.kind().c_str(), max_v, max_a, max_w);
  EXPECT_LT(max_v, 1e-7) << "velocity vs finite differences of position, m/s";
  EXPECT_LT(max_a, 1e-5) << "acceleration vs finite differences of velocity, m/s^2";
  EXPECT_LT(max_w, 1e-7) << "angular velocity vs finite differences of rotation, rad/s";
}

// Velocity, acceleration and rotation agree just before and after t.
void ExpectContinuousAt(const Trajectory& tr, double t) {
  const double e = 1e-9;
  const MotionState a = tr.Evaluate(t - e), b = tr.Evaluate(t + e);
  EXPECT_LT((a.velocity_mps - b.velocity_mps).norm(), 1e-6) << "t = " << t;
  EXPECT_LT((a.acceleration_mps2 - b.acceleration_mps2).norm(), 1e-6) << "t = " << t;
  EXPECT_LT((a.angular_velocity_radps - b.angular_velocity_radps).norm(), 1e-6);
  EXPECT_LT(a.world_from_cam.rotation.angularDistance(b.world_from_cam.rotation), 1e-6);
}

constexpr const char* kOrbit = R"(type: circumvolant
radius_m: 3.0
altitude_m: 1.7
duration_s: 60
ramp_s: 3
start_angle_deg: -90
gimbal: {look_at: [0.0, 0.0, 1.35]}
)";

constexpr const char* kPerturbations = R"(perturbations:
  bursts:
    - {start_s: 10.0, duration_s: 0.8, yaw_rate_dps: 150, pitch_rate_dps: -60}
  random_bursts: {count: 3, duration_s: 0.7, yaw_rate_dps: 120, pitch_rate_dps: 30}
  jitter: {position_sigma_m: 0.02, rotation_sigma_deg: 0.5, min_hz: 0.2, max_hz: 3}
  wind: {drift_mps: [0.02, -0.01, 0.005], ramp_s: 8, gust_m: 0.05, gust_period_s: 5}
)";

constexpr const char* kCheckpoints = R"(type: checkpoint
safety_distance_m: 0
speed_mps: 1.5
yaw_rate_dps: 40
hover_s: 2
points:
  - {name: A, position: [-3, -3, 1.5], yaw_deg: 45, pitch_deg: -5}
  - {name: B, position: [3, -3, 2.0], look_at: [0, 0, 1.35]}
  - {name: C, position: [3, 3, 1.0], yaw_deg: -135, pitch_deg: 10, hover_s: 0}
  - {name: D, position: [-3, 3, 1.5], yaw_deg: 170}
  - {name: E, position: [-3.5, -2, 1.5], yaw_deg: -170, pitch_deg: 0}
)";

constexpr const char* kHandheld = R"(type: handheld
target: [0, 0, 1.35]
look_direction_deg: 0
distance_m: 4
height_m: 1.5
amplitude_m: 1.2
period_s: 6
cycles: 4
ramp_s: 2
tremor: {enabled: true}
)";

TEST(Attitude, ChainMatchesFromYawPitchRollAndLookAt) {
  const Attitude a{{0.7, 0, 0}, {-0.3, 0, 0}, {0.2, 0, 0}};
  RotationChain chain;
  AppendAttitude(a, &chain);
  const slam::Rigid3d ref = slam::FromYawPitchRoll(Eigen::Vector3d::Zero(), 0.7 / kDeg,
                                                   -0.3 / kDeg, 0.2 / kDeg);
  EXPECT_LT((chain.rotation() - ref.RotationMatrix()).norm(), 1e-12);

  const Eigen::Vector3d eye(-2, 3, 1), target(0.5, -1, 2.5);
  RotationChain look;
  AppendAttitude(LookAtAttitude(eye, Eigen::Vector3d::Zero(), target), &look);
  EXPECT_LT((look.rotation() - slam::LookAt(eye, target).RotationMatrix()).norm(), 1e-12);
}

TEST(Profiles, RampedProfileCoversLengthAndStartsAtRest) {
  const RampedProfile p(10.0, 12.0, 2.0);
  EXPECT_DOUBLE_EQ(p.At(0.0).v, 0.0);
  EXPECT_DOUBLE_EQ(p.At(0.0).d1, 0.0);
  EXPECT_NEAR(p.At(12.0).v, 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.At(12.0).d1, 0.0);
  EXPECT_NEAR(p.cruise_speed(), 1.0, 1e-12);  // 10 m in 12 s minus one ramp
  for (double t : {2.0, 10.0}) {              // ramp ends: speed and acceleration match
    EXPECT_NEAR(p.At(t - 1e-9).d1, p.At(t + 1e-9).d1, 1e-8);
    EXPECT_NEAR(p.At(t - 1e-9).d2, p.At(t + 1e-9).d2, 1e-6);
  }
}

TEST(Circumvolant, DerivativesAreExact) { ExpectExactDerivatives(FromText(kOrbit)); }

TEST(Circumvolant, KeepsRadiusAndLookAt) {
  const Trajectory tr = FromText(kOrbit);
  EXPECT_DOUBLE_EQ(tr.duration_s(), 60.0);
  const Eigen::Vector3d target(0, 0, 1.35);
  for (double t = 0.0; t <= 60.0; t += 0.25) {
    const MotionState s = tr.Evaluate(t);
    const Eigen::Vector3d p = s.world_from_cam.translation;
    EXPECT_NEAR(p.head<2>().norm(), 3.0, 1e-12) << t;
    EXPECT_NEAR(p.z(), 1.7, 1e-12);
    const Eigen::Vector3d axis = s.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
    EXPECT_GT(axis.dot((target - p).normalized()), 1.0 - 1e-12) << t;
    // No roll: the image x axis stays horizontal.
    EXPECT_NEAR((s.world_from_cam.rotation * Eigen::Vector3d::UnitX()).z(), 0.0, 1e-12);
  }
  // Starts south of the tower, at rest; one lap ends where it began.
  const MotionState start = tr.Evaluate(0.0), end = tr.Evaluate(60.0);
  EXPECT_LT((start.world_from_cam.translation - Eigen::Vector3d(0, -3, 1.7)).norm(),
            1e-12);
  EXPECT_LT(start.velocity_mps.norm(), 1e-12);
  EXPECT_LT(end.velocity_mps.norm(), 1e-12);
  EXPECT_LT((end.world_from_cam.translation - start.world_from_cam.translation).norm(),
            1e-9);
  // Counter-clockwise: moving east at the south point.
  EXPECT_GT(tr.Evaluate(5.0).velocity_mps.x(), 0.0);
  const double cruise = 2.0 * M_PI * 3.0 / (60.0 - 3.0);
  EXPECT_NEAR(tr.Evaluate(30.0).velocity_mps.norm(), cruise, 1e-12);
  ExpectContinuousAt(tr, 3.0);
  ExpectContinuousAt(tr, 57.0);
}

TEST(Circumvolant, AltitudeProfileAndFixedPitchAreExact) {
  const Trajectory tr = FromText(R"(type: circumvolant
radius_m: 5
altitude_m: 2
altitude_end_m: 4
altitude_amplitude_m: 0.5
altitude_cycles_per_lap: 2
laps: 1.5
speed_mps: 1.2
direction: cw
gimbal: {pitch_deg: -20}
)");
  ExpectExactDerivatives(tr);
  EXPECT_NEAR(tr.Evaluate(0.0).world_from_cam.translation.z(), 2.0, 1e-12);
  EXPECT_NEAR(tr.Evaluate(tr.duration_s()).world_from_cam.translation.z(), 4.0, 1e-9);
  const MotionState s = tr.Evaluate(10.0);
  const Eigen::Vector3d axis = s.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(axis.z()), -20.0 * kDeg, 1e-12);  // pitch held
  const Eigen::Vector3d inward = -s.world_from_cam.translation.normalized();
  EXPECT_NEAR(axis.head<2>().normalized().dot(inward.head<2>().normalized()), 1.0, 1e-12);
}

TEST(Circumvolant, PerturbedDerivativesAreExact) {
  const Trajectory tr = FromText(std::string(kOrbit) + kPerturbations, 5);
  ASSERT_EQ(tr.perturbations().bursts().size(), 4u);
  ExpectExactDerivatives(tr, 2001);
  for (const RotationBurst& b : tr.perturbations().bursts()) {
    ExpectContinuousAt(tr, b.start_s);
    ExpectContinuousAt(tr, b.start_s + b.duration_s);
  }
  ExpectContinuousAt(tr, 8.0);  // end of the wind ramp
}

TEST(Perturbations, BurstReachesItsPeakRateAndReturns) {
  const Trajectory plain = FromText(kOrbit);
  const Trajectory burst = FromText(std::string(kOrbit) + R"(perturbations:
  bursts: [{start_s: 10.0, duration_s: 0.8, yaw_rate_dps: 150}]
)");
  double peak = 0.0;
  for (double t = 10.0; t <= 10.8; t += 0.001) {
    const double w = (burst.Evaluate(t).angular_velocity_radps -
                      plain.Evaluate(t).angular_velocity_radps)
                         .z();
    peak = std::max(peak, std::abs(w));
  }
  EXPECT_NEAR(peak / kDeg, 150.0, 0.1);
  for (double t : {9.99, 10.81, 20.0}) {
    EXPECT_LT(burst.Evaluate(t).world_from_cam.rotation.angularDistance(
                  plain.Evaluate(t).world_from_cam.rotation),
              1e-12);
  }
}

TEST(Checkpoint, DerivativesAreExactAndHoversAreStill) {
  const Trajectory tr = FromText(kCheckpoints);
  ExpectExactDerivatives(tr, 2001);
  ASSERT_EQ(tr.checkpoints().size(), 5u);
  for (const Checkpoint& p : tr.checkpoints()) {
    ExpectContinuousAt(tr, p.arrive_s);
    ExpectContinuousAt(tr, p.leave_s);
    const MotionState s = tr.Evaluate(0.5 * (p.arrive_s + p.leave_s));
    EXPECT_LT((s.world_from_cam.translation - p.position).norm(), 1e-12) << p.name;
    EXPECT_LT(s.velocity_mps.norm(), 1e-12);
    EXPECT_LT(s.angular_velocity_radps.norm(), 1e-12);
    const slam::Rigid3d ref =
        slam::FromYawPitchRoll(p.position, p.yaw_deg, p.pitch_deg, 0);
    EXPECT_LT(s.world_from_cam.rotation.angularDistance(ref.rotation), 1e-9) << p.name;
  }
  // B looks at [0, 0, 1.35] from [3, -3, 2].
  const MotionState b = tr.Evaluate(tr.checkpoints()[1].arrive_s);
  const Eigen::Vector3d axis = b.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_GT(
      axis.dot((Eigen::Vector3d(0, 0, 1.35) - Eigen::Vector3d(3, -3, 2)).normalized()),
      1.0 - 1e-12);
  // Transit speed limit: peak speed <= 1.5 m/s, yaw rate <= 40 deg/s.
  double v_max = 0.0, w_max = 0.0;
  for (double t = 0.0; t <= tr.duration_s(); t += 0.01) {
    v_max = std::max(v_max, tr.Evaluate(t).velocity_mps.norm());
    w_max = std::max(w_max, tr.Evaluate(t).angular_velocity_radps.norm());
  }
  EXPECT_LE(v_max, 1.5 + 1e-9);
  EXPECT_GT(v_max, 1.4);
  EXPECT_LE(w_max / kDeg, 40.0 * std::sqrt(2.0) + 1e-6);  // yaw and pitch together
}

TEST(Checkpoint, PerturbedDerivativesAreExact) {
  ExpectExactDerivatives(FromText(std::string(kCheckpoints) + kPerturbations, 3), 2001);
}

TEST(Handheld, SweepsSideToSideFacingTheTarget) {
  const Trajectory tr = FromText(kHandheld);
  EXPECT_DOUBLE_EQ(tr.duration_s(), 24.0);
  const Eigen::Vector3d target(0, 0, 1.35);
  double y_min = 0.0, y_max = 0.0;
  for (double t = 0.0; t <= 24.0; t += 0.05) {
    const MotionState s = tr.Evaluate(t);
    const Eigen::Vector3d p = s.world_from_cam.translation;
    y_min = std::min(y_min, p.y());
    y_max = std::max(y_max, p.y());
    EXPECT_NEAR(p.x(), -4.0, 0.01);  // west of the tower (tremor: mm)
    EXPECT_NEAR(p.z(), 1.5, 0.01);
    const Eigen::Vector3d axis = s.world_from_cam.rotation * Eigen::Vector3d::UnitZ();
    EXPECT_GT(axis.dot((target - p).normalized()), std::cos(1.0 * kDeg));  // tremor
    EXPECT_GT(axis.x(), 0.9);                                              // looking east
  }
  EXPECT_NEAR(y_max, 1.2, 0.02);
  EXPECT_NEAR(y_min, -1.2, 0.02);
}

TEST(Handheld, DerivativesAreExactWithTremorAndPerturbations) {
  ExpectExactDerivatives(FromText(kHandheld), 2001);
  ExpectExactDerivatives(FromText(std::string(kHandheld) + kPerturbations, 9), 2001);
}

TEST(Trajectory, SameSeedSameTrajectoryOtherSeedDiffers) {
  const std::string text = std::string(kOrbit) + kPerturbations;
  const Trajectory a = FromText(text, 42), b = FromText(text, 42), c = FromText(text, 43);
  double diff_same = 0.0, diff_other = 0.0;
  for (double t = 0.0; t <= 60.0; t += 0.1) {
    const slam::Rigid3d pa = a.WorldFromCam(t), pb = b.WorldFromCam(t),
                        pc = c.WorldFromCam(t);
    diff_same = std::max(diff_same, (pa.translation - pb.translation).norm() +
                                        pa.rotation.angularDistance(pb.rotation));
    diff_other = std::max(diff_other, (pa.translation - pc.translation).norm() +
                                          pa.rotation.angularDistance(pc.rotation));
  }
  EXPECT_EQ(diff_same, 0.0);
  EXPECT_GT(diff_other, 1e-3);
}

TEST(Trajectory, FrameTimestampsAndShutterPoses) {
  const Trajectory tr = FromText(kOrbit);
  const std::vector<slam::TimestampNs> ts = tr.FrameTimestamps();
  ASSERT_EQ(ts.size(), 1200u);  // 60 s at 20 Hz; the last shutter closes at 59.9525 s
  EXPECT_EQ(ts[0], 0);
  EXPECT_EQ(ts[1], 50'000'000);
  EXPECT_EQ(ts.back(), 59'950'000'000);
  const FramePoses f = tr.Frame(600);
  EXPECT_EQ(f.t_ns, 30'000'000'000);
  EXPECT_EQ(f.shutter_close_ns, 30'002'500'000);
  EXPECT_LT((f.world_from_cam.translation - tr.WorldFromCam(30.0).translation).norm(),
            1e-12);
  const double moved =
      (f.world_from_cam_shutter_close.translation - f.world_from_cam.translation).norm();
  EXPECT_NEAR(moved, tr.Evaluate(30.0).velocity_mps.norm() * 0.0025, 1e-6);
}

}  // namespace
}  // namespace ptisim::sim
