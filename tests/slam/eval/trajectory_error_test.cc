#include "slam/eval/trajectory_error.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/slam/eval/synthetic_trajectory.h"

namespace ptisim::slam {
namespace {

constexpr TimestampNs kMs = 1'000'000;

void ExpectStats(const ErrorStats& s, double rmse, double mean, double median, double max,
                 double min, double sd, double tol = 1e-12) {
  EXPECT_NEAR(s.rmse, rmse, tol);
  EXPECT_NEAR(s.mean, mean, tol);
  EXPECT_NEAR(s.median, median, tol);
  EXPECT_NEAR(s.max, max, tol);
  EXPECT_NEAR(s.min, min, tol);
  EXPECT_NEAR(s.sd, sd, tol);
}

// `poses` with each position moved by offset(i).
template <typename F>
std::vector<StampedPose> Shifted(std::vector<StampedPose> poses, F offset) {
  for (size_t i = 0; i < poses.size(); ++i)
    poses[i].world_from_cam.translation += offset(i);
  return poses;
}

TEST(Summarize, MatchesClosedForm) {
  ExpectStats(Summarize({4, 1, 3, 2}), std::sqrt(7.5), 2.5, 2.5, 4, 1, std::sqrt(1.25));
  ExpectStats(Summarize({3, 1, 2}), std::sqrt(14.0 / 3), 2, 2, 3, 1, std::sqrt(2.0 / 3));
  EXPECT_EQ(Summarize({3, 1, 2}).count, 3);
  const ErrorStats empty = Summarize({});
  EXPECT_EQ(empty.count, 0);
  EXPECT_EQ(empty.rmse, 0.0);
}

TEST(Summarize, PaperTable2ObeysRmseIdentityWithPopulationSd) {
  // Table 2, PTI-SLAM resultant: rmse^2 = mean^2 + sd^2 with the population
  // SD, the convention Summarize follows.
  EXPECT_NEAR(std::hypot(0.1219, 0.0779), 0.1447, 5e-4);
  const ErrorStats s = Summarize({0.1, 0.2, 0.4, 0.8});
  EXPECT_NEAR(s.rmse * s.rmse, s.mean * s.mean + s.sd * s.sd, 1e-12);
}

TEST(ComputeAte, ConstantOffsetWithoutAlignmentGivesOffsetPerAxis) {
  const auto truth = testing::MakeOrbit(100);
  const Eigen::Vector3d d(0.3, -0.4, 1.2);  // |d| = 1.3
  const auto estimate = Shifted(truth, [&](size_t) { return d; });
  const AteResult ate = ComputeAte(estimate, truth, Alignment::kNone);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  EXPECT_EQ(ate.matched, 100);
  ExpectStats(ate.x, 0.3, 0.3, 0.3, 0.3, 0.3, 0.0, 1e-12);
  ExpectStats(ate.y, 0.4, 0.4, 0.4, 0.4, 0.4, 0.0, 1e-12);
  ExpectStats(ate.z, 1.2, 1.2, 1.2, 1.2, 1.2, 0.0, 1e-12);
  ExpectStats(ate.resultant, 1.3, 1.3, 1.3, 1.3, 1.3, 0.0, 1e-12);
  ASSERT_EQ(ate.per_pose_error_m.size(), 100u);
  ASSERT_EQ(ate.t_ns.size(), 100u);
  EXPECT_EQ(ate.t_ns[3], truth[3].t_ns);
  // A rigid alignment absorbs the offset.
  const AteResult se3 = ComputeAte(estimate, truth, Alignment::kSe3);
  EXPECT_LT(se3.resultant.rmse, 1e-9);
  EXPECT_LT((se3.truth_from_estimate.translation + d).norm(), 1e-9);
}

TEST(ComputeAte, AlternatingErrorsGiveClosedFormStats) {
  // Errors along x alternate +a, -b: |e| is a or b for half the poses each.
  const double a = 0.1, b = 0.3;
  const auto truth = testing::MakeOrbit(100);
  const auto estimate =
      Shifted(truth, [&](size_t i) { return Eigen::Vector3d(i % 2 ? -b : a, 0, 0); });
  const AteResult ate = ComputeAte(estimate, truth, Alignment::kNone);
  ASSERT_TRUE(ate.ok());
  const double rmse = std::sqrt((a * a + b * b) / 2), mean = (a + b) / 2,
               sd = (b - a) / 2;
  ExpectStats(ate.resultant, rmse, mean, mean, b, a, sd, 1e-12);
  ExpectStats(ate.x, rmse, mean, mean, b, a, sd, 1e-12);
  ExpectStats(ate.y, 0, 0, 0, 0, 0, 0, 1e-12);
}

TEST(ComputeAte, Sim3CopyIsExactOnlyWithSim3) {
  const auto truth = testing::MakeOrbit(120);
  const Sim3d map_from_world = testing::SomeSim3(0.37);
  const auto estimate = testing::Transformed(truth, map_from_world);
  const AteResult sim3 = ComputeAte(estimate, truth, Alignment::kSim3);
  ASSERT_TRUE(sim3.ok());
  EXPECT_LT(sim3.resultant.rmse, 1e-9);
  EXPECT_NEAR(sim3.truth_from_estimate.scale, 1.0 / 0.37, 1e-9);
  const AteResult se3 = ComputeAte(estimate, truth, Alignment::kSe3);
  ASSERT_TRUE(se3.ok());
  // Unit scale leaves the 0.37x orbit (radius 2 m) about 1.26 m off in radius.
  EXPECT_GT(se3.resultant.rmse, 0.5);
  EXPECT_GT(ComputeAte(estimate, truth, Alignment::kNone).resultant.rmse, 1.0);
}

TEST(ComputeAte, TimeOffsetBeyondToleranceFailsNamingRanges) {
  const auto truth = testing::MakeOrbit(10, 50 * kMs, 0);
  const auto estimate = testing::MakeOrbit(10, 50 * kMs, 100'000 * kMs);
  const AteResult ate = ComputeAte(estimate, truth, Alignment::kSim3);
  EXPECT_FALSE(ate.ok());
  EXPECT_EQ(ate.matched, 0);
  EXPECT_NE(ate.failure.find("100.000-100.450 s"), std::string::npos) << ate.failure;
  EXPECT_NE(ate.failure.find("0.000-0.450 s"), std::string::npos) << ate.failure;
  // Within the tolerance it matches.
  EXPECT_TRUE(ComputeAte(testing::MakeOrbit(10, 50 * kMs, 8 * kMs), truth,
                         Alignment::kSim3, 10 * kMs)
                  .ok());
}

TEST(ComputeAte, TooFewMatchesForAlignmentFails) {
  const auto truth = testing::MakeOrbit(2);
  const AteResult ate = ComputeAte(truth, truth, Alignment::kSe3);
  EXPECT_FALSE(ate.ok());
  EXPECT_EQ(ate.matched, 2);
  EXPECT_NE(ate.failure.find("se3"), std::string::npos) << ate.failure;
  EXPECT_TRUE(ComputeAte(truth, truth, Alignment::kNone).ok());
}

// Identity orientation, moving along +z at 1 m/s, 20 Hz.
std::vector<StampedPose> StraightUp(int n) {
  std::vector<StampedPose> poses;
  for (int i = 0; i < n; ++i) {
    poses.push_back({i * 50 * kMs, Rigid3d(Eigen::Quaterniond::Identity(),
                                           Eigen::Vector3d(0, 0, 0.05 * i))});
  }
  return poses;
}

TEST(ComputeRpe, IdenticalAndOffsetCopiesHaveZeroError) {
  const auto truth = testing::MakeOrbit(100);  // 4.95 s at 20 Hz
  // 0.4 s: the 10 % tolerance is under one frame, so only exact pairs.
  const RpeResult same = ComputeRpe(truth, truth, 400 * kMs, Alignment::kNone);
  ASSERT_TRUE(same.ok()) << same.failure;
  EXPECT_EQ(same.pairs, 92);  // i with t_i + 0.4 s <= 4.95 s
  EXPECT_LT(same.translation_m.max, 1e-12);
  EXPECT_LT(same.rotation_deg.max, 1e-6);
  const auto moved = Shifted(truth, [](size_t) { return Eigen::Vector3d(5, -3, 1); });
  EXPECT_LT(ComputeRpe(moved, truth, 400 * kMs, Alignment::kNone).translation_m.max,
            1e-9);
}

TEST(ComputeRpe, ScaledCopyGivesScaleErrorUnlessSim3) {
  const auto truth = testing::MakeOrbit(100);
  const double s = 0.37;
  const auto estimate = testing::Transformed(truth, testing::SomeSim3(s));
  const RpeResult sim3 = ComputeRpe(estimate, truth, 400 * kMs, Alignment::kSim3);
  ASSERT_TRUE(sim3.ok());
  EXPECT_NEAR(sim3.scale, 1.0 / s, 1e-9);
  EXPECT_LT(sim3.translation_m.max, 1e-9);
  EXPECT_LT(sim3.rotation_deg.max, 1e-6);
  // Rigid: error translation = (s - 1) R_rel^T t_rel, so |e| = (1 - s) |t_rel|.
  const RpeResult se3 = ComputeRpe(estimate, truth, 400 * kMs, Alignment::kSe3);
  ASSERT_TRUE(se3.ok());
  std::vector<double> expected;
  for (size_t i = 0; i + 8 < truth.size(); ++i) {
    expected.push_back((1.0 - s) * (truth[i + 8].world_from_cam.translation -
                                    truth[i].world_from_cam.translation)
                                       .norm());
  }
  const ErrorStats want = Summarize(expected);
  EXPECT_EQ(se3.pairs, want.count);
  EXPECT_NEAR(se3.translation_m.rmse, want.rmse, 1e-9);
  EXPECT_NEAR(se3.translation_m.max, want.max, 1e-9);
  EXPECT_LT(se3.rotation_deg.max, 1e-6);
}

TEST(ComputeRpe, RotationDriftGivesRateTimesDelta) {
  // The estimate yaws at 10 deg/s about the path's own (z) axis: relative
  // rotation error is 10 deg/s * delta for every pair, translation unaffected.
  const auto truth = StraightUp(60);
  std::vector<StampedPose> estimate = truth;
  for (StampedPose& p : estimate) {
    p.world_from_cam.rotation = Eigen::AngleAxisd(
        10.0 * M_PI / 180.0 * NsToSeconds(p.t_ns), Eigen::Vector3d::UnitZ());
  }
  const RpeResult rpe = ComputeRpe(estimate, truth, 400 * kMs, Alignment::kSe3);
  ASSERT_TRUE(rpe.ok()) << rpe.failure;  // a straight path needs no alignment for se3
  EXPECT_EQ(rpe.pairs, 52);
  EXPECT_NEAR(rpe.rotation_deg.min, 4.0, 1e-9);
  EXPECT_NEAR(rpe.rotation_deg.max, 4.0, 1e-9);
  EXPECT_LT(rpe.translation_m.max, 1e-12);
  // Sim3 cannot align a straight line.
  EXPECT_FALSE(ComputeRpe(estimate, truth, 400 * kMs, Alignment::kSim3).ok());
}

TEST(ComputeRpe, SpeedErrorGivesClosedFormTranslation) {
  const auto truth = StraightUp(60);  // 1 m/s
  auto estimate = truth;
  for (StampedPose& p : estimate) p.world_from_cam.translation *= 1.2;  // 1.2 m/s
  const RpeResult rpe = ComputeRpe(estimate, truth, 400 * kMs, Alignment::kNone);
  ASSERT_TRUE(rpe.ok());
  EXPECT_EQ(rpe.pairs, 52);
  EXPECT_NEAR(rpe.translation_m.min, 0.08, 1e-9);  // 0.2 m/s * 0.4 s
  EXPECT_NEAR(rpe.translation_m.max, 0.08, 1e-9);
}

TEST(ComputeRpe, PairsAcceptNearbyPartnerWithinTenPercent) {
  auto truth = StraightUp(60);
  truth.erase(truth.begin() + 20);  // the exact 1 s partner of pose 0 is gone
  const auto matches = AssociateByTime(truth, truth);
  const RpeResult rpe = ComputeRpe(matches, 1000 * kMs, Alignment::kNone);
  // Original poses 0..39 but 20 pair with a partner about 1 s on (pose 0 with
  // 1.05 s), and 40, 41 with the last pose (2.95 s, 0.95 and 0.90 s on).
  EXPECT_EQ(rpe.pairs, 41);
  EXPECT_NEAR(rpe.translation_m.max, 0.0, 1e-12);
  const RpeResult none = ComputeRpe(matches, 10'000 * kMs, Alignment::kNone);
  EXPECT_FALSE(none.ok());
  EXPECT_NE(none.failure.find("10.000 s"), std::string::npos) << none.failure;
}

}  // namespace
}  // namespace ptisim::slam
