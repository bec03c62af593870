#include "slam/eval/success_rule.h"

#include <gtest/gtest.h>

#include "tests/slam/eval/synthetic_trajectory.h"

namespace ptisim::slam {
namespace {

constexpr TimestampNs kFrameNs = 50'000'000;  // 20 Hz

// `n` frames at 20 Hz, tracked except those in [lost_from, lost_to).
std::vector<FrameTracking> Frames(int n, int lost_from = -1, int lost_to = -1) {
  std::vector<FrameTracking> frames;
  for (int i = 0; i < n; ++i)
    frames.push_back({i * kFrameNs, !(i >= lost_from && i < lost_to)});
  return frames;
}

TEST(SuccessRule, SceneScaleOfOrbitIsAboutItsRadius) {
  // A helix of radius 2 m climbing 1 m: RMS distance from the centroid is
  // sqrt(r^2 + h^2 / 12) for a uniform climb.
  const auto orbit = testing::MakeOrbit(400, kFrameNs, 0, 2.0);
  EXPECT_NEAR(SuccessRule::SceneScaleM(orbit), std::sqrt(4.0 + 1.0 / 12.0), 1e-3);
  EXPECT_EQ(SuccessRule::SceneScaleM({}), 0.0);
}

TEST(SuccessRule, ThresholdScalesWithSceneAndHonoursOverride) {
  const SuccessRule rule{SuccessRule::Options()};
  const auto paper_size = testing::MakeOrbit(400, kFrameNs, 0, 2.0);
  const auto big = testing::MakeOrbit(400, kFrameNs, 0, 20.0);
  const double paper_scale = SuccessRule::SceneScaleM(paper_size);
  EXPECT_NEAR(rule.AteThresholdM(paper_size), 0.8 * paper_scale / 2.0, 1e-12);
  EXPECT_NEAR(rule.AteThresholdM(paper_size), 0.8, 0.02);  // the paper's own limit
  EXPECT_NEAR(rule.AteThresholdM(big), 0.8 * SuccessRule::SceneScaleM(big) / 2.0, 1e-12);
  SuccessRule::Options fixed;
  fixed.ate_threshold_m = 0.25;
  EXPECT_EQ(SuccessRule(fixed).AteThresholdM(big), 0.25);
}

TEST(SuccessRule, TrackedRunWithSmallErrorSucceeds) {
  const SuccessRule rule{SuccessRule::Options()};
  const auto truth = testing::MakeOrbit(200);
  const RunVerdict v = rule.Judge(Frames(200), 0.15, truth);
  EXPECT_TRUE(v.success) << v.reason;
  EXPECT_EQ(v.lost_tail_s, 0.0);
  EXPECT_GT(v.ate_threshold_m, 0.15);
}

TEST(SuccessRule, LostThenRelocalisedSucceeds) {
  const SuccessRule rule{SuccessRule::Options()};
  const RunVerdict v = rule.Judge(Frames(200, 50, 150), 0.15, testing::MakeOrbit(200));
  EXPECT_TRUE(v.success) << v.reason;  // 5 s lost, but recovered
}

TEST(SuccessRule, LostWithoutRecoveryFails) {
  const SuccessRule rule{SuccessRule::Options()};
  const auto truth = testing::MakeOrbit(200);
  const RunVerdict v = rule.Judge(Frames(200, 100, 200), 0.15, truth);
  EXPECT_FALSE(v.success);
  EXPECT_NEAR(v.lost_tail_s, 100 * 0.05, 1e-12);  // last tracked frame 99, last frame 199
  EXPECT_NE(v.reason.find("lost"), std::string::npos) << v.reason;
  // A short lost tail (0.5 s <= 1 s) is tolerated.
  EXPECT_TRUE(rule.Judge(Frames(200, 190, 200), 0.15, truth).success);
  SuccessRule::Options strict;
  strict.max_lost_tail_s = 0.2;
  EXPECT_FALSE(SuccessRule(strict).Judge(Frames(200, 190, 200), 0.15, truth).success);
}

TEST(SuccessRule, LargeErrorFails) {
  const SuccessRule rule{SuccessRule::Options()};
  const auto truth = testing::MakeOrbit(200);
  const double limit = rule.AteThresholdM(truth);
  EXPECT_TRUE(rule.Judge(Frames(200), limit * 0.99, truth).success);
  const RunVerdict v = rule.Judge(Frames(200), limit * 1.01, truth);
  EXPECT_FALSE(v.success);
  EXPECT_NE(v.reason.find("exceeds"), std::string::npos) << v.reason;
}

TEST(SuccessRule, NeverInitialisedOrNeverTrackedOrNoAteFails) {
  const SuccessRule rule{SuccessRule::Options()};
  const auto truth = testing::MakeOrbit(200);
  EXPECT_FALSE(rule.Judge({}, 0.1, truth).success);
  EXPECT_FALSE(
      rule.Judge(Frames(10, 0, 10), 0.1, truth).success);  // 0.45 s, none tracked
  const RunVerdict no_ate = rule.Judge(Frames(200), std::nullopt, truth);
  EXPECT_FALSE(no_ate.success);
  EXPECT_NE(no_ate.reason.find("ATE"), std::string::npos);
}

TEST(SuccessRule, DatesTheFailure) {
  const SuccessRule rule{SuccessRule::Options()};
  const auto truth = testing::MakeOrbit(200);
  EXPECT_FALSE(rule.Judge(Frames(200), 0.15, truth).failure_t_ns.has_value());
  // Lost from frame 100 to the end: broken at frame 100.
  EXPECT_EQ(rule.Judge(Frames(200, 100, 200), 0.15, truth).failure_t_ns, 100 * kFrameNs);
  EXPECT_EQ(rule.Judge(Frames(10, 0, 10), 0.1, truth).failure_t_ns, 0);
  EXPECT_EQ(rule.Judge({}, 0.1, truth).failure_t_ns, truth.front().t_ns);
  // Too large an ATE: broken at the first pose over the limit.
  const double limit = rule.AteThresholdM(truth);
  AteResult ate;
  for (int i = 0; i < 200; ++i) {
    ate.t_ns.push_back(i * kFrameNs);
    ate.per_pose_error_m.push_back(i < 150 ? 0.1 * limit : 3.0 * limit);
  }
  ate.resultant = Summarize(ate.per_pose_error_m);
  const RunVerdict v = rule.Judge(Frames(200), ate, truth);
  ASSERT_FALSE(v.success);
  EXPECT_EQ(v.failure_t_ns, 150 * kFrameNs);
  // The lost tail wins over the error (it is the first case of the rule).
  EXPECT_EQ(rule.Judge(Frames(200, 120, 200), ate, truth).failure_t_ns, 120 * kFrameNs);
  // A pass with the AteResult: no date.
  for (double& e : ate.per_pose_error_m) e = 0.1 * limit;
  ate.resultant = Summarize(ate.per_pose_error_m);
  EXPECT_FALSE(rule.Judge(Frames(200), ate, truth).failure_t_ns.has_value());
}

TEST(SuccessRule, OptionsCheckRejectsNonsense) {
  SuccessRule::Options o;
  EXPECT_TRUE(o.Check());
  o.paper_scene_scale_m = 0.0;
  EXPECT_FALSE(o.Check());
  o = SuccessRule::Options();
  o.ate_threshold_m = -1.0;
  EXPECT_FALSE(o.Check());
}

}  // namespace
}  // namespace ptisim::slam
