#include "slam/eval/trajectory_alignment.h"

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "tests/slam/eval/synthetic_trajectory.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::slam {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    points.emplace_back(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(0, 4));
  }
  return points;
}

std::vector<Eigen::Vector3d> Apply(const Sim3d& t,
                                   const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& x : p) out.push_back(t * x);
  return out;
}

void ExpectSim3Near(const Sim3d& a, const Sim3d& b, double tol) {
  EXPECT_NEAR(a.scale, b.scale, tol);
  EXPECT_NEAR(a.rotation.angularDistance(b.rotation), 0.0, tol);
  EXPECT_LT((a.translation - b.translation).norm(), tol);
}

TEST(AlignPositions, Sim3RecoversKnownSimilarityExactly) {
  const std::vector<Eigen::Vector3d> estimate = RandomPoints(50, 1);
  const Sim3d truth_from_estimate = testing::SomeSim3(2.5);
  const auto found =
      AlignPositions(estimate, Apply(truth_from_estimate, estimate), Alignment::kSim3);
  ASSERT_TRUE(found.has_value());
  ExpectSim3Near(*found, truth_from_estimate, 1e-9);
}

TEST(AlignPositions, Sim3RecoversSimilarityFromThreePoints) {
  const std::vector<Eigen::Vector3d> estimate = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  const Sim3d truth_from_estimate = testing::SomeSim3(0.2);
  const auto found =
      AlignPositions(estimate, Apply(truth_from_estimate, estimate), Alignment::kSim3);
  ASSERT_TRUE(found.has_value());
  ExpectSim3Near(*found, truth_from_estimate, 1e-9);
}

TEST(AlignPositions, Se3RecoversRigidTransformWithUnitScale) {
  const std::vector<Eigen::Vector3d> estimate = RandomPoints(30, 2);
  const Sim3d rigid = testing::SomeSim3(1.0);
  const auto found = AlignPositions(estimate, Apply(rigid, estimate), Alignment::kSe3);
  ASSERT_TRUE(found.has_value());
  ExpectSim3Near(*found, rigid, 1e-9);
}

TEST(AlignPositions, Se3KeepsUnitScaleWhenTruthIsScaled) {
  const std::vector<Eigen::Vector3d> estimate = RandomPoints(30, 3);
  const auto found =
      AlignPositions(estimate, Apply(testing::SomeSim3(3.0), estimate), Alignment::kSe3);
  ASSERT_TRUE(found.has_value());
  EXPECT_DOUBLE_EQ(found->scale, 1.0);
  const auto sim =
      AlignPositions(estimate, Apply(testing::SomeSim3(3.0), estimate), Alignment::kSim3);
  EXPECT_NEAR(sim->scale, 3.0, 1e-9);
}

TEST(AlignPositions, NoneIsIdentity) {
  const std::vector<Eigen::Vector3d> estimate = RandomPoints(10, 4);
  const auto found =
      AlignPositions(estimate, Apply(testing::SomeSim3(), estimate), Alignment::kNone);
  ASSERT_TRUE(found.has_value());
  ExpectSim3Near(*found, Sim3d(), 1e-15);
  // None needs no points at all.
  EXPECT_TRUE(AlignPositions({}, {}, Alignment::kNone).has_value());
}

TEST(AlignPositions, NoisyPointsGiveLeastSquaresNearTruth) {
  const std::vector<Eigen::Vector3d> estimate = RandomPoints(400, 5);
  const Sim3d truth_from_estimate = testing::SomeSim3(1.7);
  std::vector<Eigen::Vector3d> truth = Apply(truth_from_estimate, estimate);
  Rng rng(6);
  for (Eigen::Vector3d& p : truth)
    p += Eigen::Vector3d(rng.Normal(0, 0.01), rng.Normal(0, 0.01), rng.Normal(0, 0.01));
  const auto found = AlignPositions(estimate, truth, Alignment::kSim3);
  ASSERT_TRUE(found.has_value());
  ExpectSim3Near(*found, truth_from_estimate, 5e-3);
}

TEST(AlignPositions, RefusesTooFewOrCollinearPoints) {
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 1, 1}};
  EXPECT_FALSE(AlignPositions(two, two, Alignment::kSe3).has_value());
  EXPECT_FALSE(AlignPositions(two, two, Alignment::kSim3).has_value());
  const std::vector<Eigen::Vector3d> line = {
      {0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {-3, -3, -3}};
  EXPECT_FALSE(AlignPositions(line, line, Alignment::kSim3).has_value());
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(AlignPositions(same, same, Alignment::kSe3).has_value());
}

TEST(Alignment, ParsesNamesAndRejectsOthers) {
  EXPECT_EQ(ParseAlignment("none"), Alignment::kNone);
  EXPECT_EQ(ParseAlignment("se3"), Alignment::kSe3);
  EXPECT_EQ(ParseAlignment("sim3"), Alignment::kSim3);
  for (Alignment a : {Alignment::kNone, Alignment::kSe3, Alignment::kSim3}) {
    EXPECT_EQ(ParseAlignment(AlignmentName(a)), a);
  }
  testing::ExpectInputError([] { ParseAlignment("Sim3", "--align"); },
                            {"--align", "Sim3", "sim3"});
}

}  // namespace
}  // namespace ptisim::slam
