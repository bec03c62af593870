#include "slam/eval/association.h"

#include <gtest/gtest.h>

#include "tests/slam/eval/synthetic_trajectory.h"

namespace ptisim::slam {
namespace {

constexpr TimestampNs kMs = 1'000'000;

std::vector<StampedPose> AtTimesMs(const std::vector<int>& times_ms) {
  std::vector<StampedPose> poses;
  for (int t : times_ms) {
    poses.push_back(
        {t * kMs, Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(t, 0, 0))});
  }
  return poses;
}

TEST(AssociateByTime, IdenticalTimesMatchOneToOne) {
  const auto truth = testing::MakeOrbit(20);
  const auto matches = AssociateByTime(truth, truth);
  ASSERT_EQ(matches.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(matches[i].estimate_index, i);
    EXPECT_EQ(matches[i].truth_index, i);
    EXPECT_EQ(matches[i].dt_ns, 0);
  }
}

TEST(AssociateByTime, OffsetTimestampsWithinToleranceMatch) {
  const auto truth = testing::MakeOrbit(20, 50 * kMs, 0);
  const auto estimate = testing::MakeOrbit(20, 50 * kMs, 7 * kMs);  // 7 ms late
  const auto matches = AssociateByTime(estimate, truth);
  ASSERT_EQ(matches.size(), 20u);
  for (const MatchedPose& m : matches) {
    EXPECT_EQ(m.truth_index, m.estimate_index);
    EXPECT_EQ(m.dt_ns, -7 * kMs);
    EXPECT_EQ(m.t_ns, estimate[m.estimate_index].t_ns);
  }
  AssociationOptions tight;
  tight.max_dt_ns = 5 * kMs;
  EXPECT_TRUE(AssociateByTime(estimate, truth, tight).empty());
}

TEST(AssociateByTime, MissingPosesStayUnmatched) {
  const auto truth = AtTimesMs({0, 50, 100, 150, 200, 250});
  const auto estimate = AtTimesMs({0, 100, 101, 250, 400});  // 101 is a duplicate-ish
  const auto matches = AssociateByTime(estimate, truth);
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].truth_index, 0);
  EXPECT_EQ(matches[1].truth_index, 2);
  EXPECT_EQ(matches[1].estimate_index, 1);  // exact beats 1 ms off
  EXPECT_EQ(matches[2].truth_index, 5);
}

TEST(AssociateByTime, EachTruthUsedOnceClosestWins) {
  // Two estimates near one truth: the closer one (6 ms, dt 1 ms) gets it,
  // although the earlier one (0 ms, dt 5 ms) comes first in time.
  const auto truth = AtTimesMs({5});
  const auto estimate = AtTimesMs({0, 6});
  const auto matches = AssociateByTime(estimate, truth);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].estimate_index, 1);
  EXPECT_EQ(matches[0].dt_ns, -1 * kMs);
}

TEST(AssociateByTime, MatchesNeverCrossInTime) {
  // Closest first takes 5->6 (1 ms); the next candidate left, 7->0 (7 ms),
  // would cross it in time and is refused.
  const auto truth = AtTimesMs({0, 6});
  const auto estimate = AtTimesMs({5, 7});
  const auto matches = AssociateByTime(estimate, truth);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].estimate_index, 0);
  EXPECT_EQ(matches[0].truth_index, 1);
  // A longer sequence with jittered times: matches strictly increase in both.
  std::vector<int> est_ms, truth_ms;
  for (int i = 0; i < 200; ++i) {
    truth_ms.push_back(10 * i + (i * 7) % 5);
    est_ms.push_back(10 * i + (i * 3) % 9 - 4);
  }
  const auto many = AssociateByTime(AtTimesMs(est_ms), AtTimesMs(truth_ms));
  EXPECT_GT(many.size(), 150u);
  for (size_t i = 1; i < many.size(); ++i) {
    EXPECT_LT(many[i - 1].truth_index, many[i].truth_index);
    EXPECT_LT(many[i - 1].estimate_index, many[i].estimate_index);
  }
}

TEST(AssociateByTime, UnsortedInputGivesSortedMatchesWithOriginalIndices) {
  const auto truth = AtTimesMs({200, 0, 100});
  const auto estimate = AtTimesMs({101, 199, 2});
  const auto matches = AssociateByTime(estimate, truth);
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].estimate_index, 2);
  EXPECT_EQ(matches[0].truth_index, 1);
  EXPECT_EQ(matches[1].truth_index, 2);
  EXPECT_EQ(matches[2].truth_index, 0);
  EXPECT_DOUBLE_EQ(matches[2].truth.translation.x(), 200.0);
}

TEST(AssociateByTime, InterpolatesDenseTruth) {
  const auto truth = AtTimesMs({0, 10, 20, 30});  // x = t in ms
  const auto estimate = AtTimesMs({-5, 0, 4, 25, 30, 31});
  AssociationOptions o;
  o.interpolate_truth = true;
  const auto matches = AssociateByTime(estimate, truth, o);
  ASSERT_EQ(matches.size(), 4u);  // -5 and 31 lie outside the truth
  EXPECT_NEAR(matches[0].truth.translation.x(), 0.0, 1e-12);
  EXPECT_NEAR(matches[1].truth.translation.x(), 4.0, 1e-12);
  EXPECT_NEAR(matches[2].truth.translation.x(), 25.0, 1e-12);
  EXPECT_NEAR(matches[3].truth.translation.x(), 30.0, 1e-12);
  o.max_interpolation_gap_ns = 5 * kMs;  // only exact hits remain
  EXPECT_EQ(AssociateByTime(estimate, truth, o).size(), 2u);
}

TEST(DescribeTimeRanges, NamesBothRanges) {
  const std::string s =
      DescribeTimeRanges(AtTimesMs({0, 4950}), AtTimesMs({100000}), 10 * kMs);
  EXPECT_NE(s.find("0.000-4.950 s (2 poses)"), std::string::npos) << s;
  EXPECT_NE(s.find("100.000-100.000 s (1 poses)"), std::string::npos) << s;
  EXPECT_NE(s.find("10 ms"), std::string::npos) << s;
}

}  // namespace
}  // namespace ptisim::slam
