#include "slam/geo/object_matching.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "tests/slam/geo/survey_layouts.h"

namespace ptisim::slam {
namespace {

using testing::DoubleCircuit;
using testing::MiniatureTower;
using testing::Points;
using testing::ToSlam;
using testing::TrueEnuFromSlam;

double RotationErrorDeg(const Sim3d& a, const Sim3d& b) {
  return a.rotation.angularDistance(b.rotation) * 180.0 / M_PI;
}

TEST(ObjectMatching, RecoversKnownSim3AndPermutationWithNoise) {
  const Points enu = MiniatureTower();
  const std::vector<int> order = {4, 0, 6, 2, 5, 1, 3};  // slam k is survey order[k]
  const Sim3d truth = TrueEnuFromSlam();
  const Points slam = ToSlam(enu, order, truth, 0.02, 7);
  const ObjectMatch m = MatchObjects(slam, enu, ObjectMatchingOptions());
  ASSERT_TRUE(m.ok()) << m.reason;
  ASSERT_EQ(m.pairs.size(), 7u);
  for (const auto& [s, e] : m.pairs) EXPECT_EQ(e, order[s]) << "slam " << s;
  const double scale_error = std::abs(m.enu_from_slam.scale / truth.scale - 1.0);
  const double rotation_error_deg = RotationErrorDeg(m.enu_from_slam, truth);
  double max_point_error_m = 0.0;
  for (const Eigen::Vector3d& p : slam)
    max_point_error_m =
        std::max(max_point_error_m, (m.enu_from_slam * p - truth * p).norm());
  std::printf(
      "7 objects, 2 cm noise: scale %.3f%%, rotation %.3f deg, "
      "max point %.4f m, rms %.4f m\n",
      100 * scale_error, rotation_error_deg, max_point_error_m, m.rms_m);
  EXPECT_LT(scale_error, 0.02);
  EXPECT_LT(rotation_error_deg, 2.0);
  EXPECT_LT(max_point_error_m, 0.04);
  EXPECT_LT(m.rms_m, 0.05);
  EXPECT_GT(m.rms_m, 0.005);  // the noise is there
}

TEST(ObjectMatching, RightForTwentySeedsOfFiveCentimetreNoise) {
  // The acceptance asks for the right association in 20 of 20 runs; here
  // with 5 cm per axis (the object-error budget), random frames and scales.
  const Points enu = MiniatureTower();
  int right = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(100 + seed);
    const Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    const Sim3d truth(
        rng.Uniform(0.2, 5.0),
        Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0, M_PI), axis.normalized())),
        Eigen::Vector3d(rng.Normal(0, 10), rng.Normal(0, 10), rng.Normal(0, 10)));
    const ObjectMatch m =
        MatchObjects(ToSlam(enu, {0, 1, 2, 3, 4, 5, 6}, truth, 0.05, seed), enu,
                     ObjectMatchingOptions());
    bool all = m.ok() && m.pairs.size() == 7u;
    for (const auto& [s, e] : m.pairs) all = all && s == e;
    right += all;
    EXPECT_TRUE(all) << "seed " << seed << ": " << m.reason;
  }
  std::printf("5 cm noise: right in %d of 20 seeds\n", right);
}

TEST(ObjectMatching, IgnoresGhostsAndUnmappedSurveyedObjects) {
  // SLAM maps six of the seven strings (not survey 5) and one ghost about 1 m
  // off the nearest string.
  const Points enu = MiniatureTower();
  const std::vector<int> order = {2, 6, 0, 3, 1, 4};
  const Sim3d truth = TrueEnuFromSlam();
  Points slam = ToSlam(enu, order, truth, 0.02, 11);
  slam.insert(slam.begin() + 3, truth.Inverse() * Eigen::Vector3d(0.0, 0.5, 1.3));
  const ObjectMatch m = MatchObjects(slam, enu, ObjectMatchingOptions());
  ASSERT_TRUE(m.ok()) << m.reason;
  ASSERT_EQ(m.pairs.size(), 6u);
  for (const auto& [s, e] : m.pairs) {
    EXPECT_NE(s, 3) << "the ghost was paired";
    EXPECT_EQ(e, order[s < 3 ? s : s - 1]);
    EXPECT_NE(e, 5);
  }
}

TEST(ObjectMatching, AnUnmergedCopyOfAnObjectIsNoAmbiguity) {
  // All seven strings, and a second copy of survey 6 mapped 10 cm beside the
  // first (seed 15 of the default orbit had one such pair for 20 s). Pairing
  // the copy instead fits almost as well, but it moves no other pair: the
  // layout is not ambiguous, and the nearer copy wins.
  const Points enu = MiniatureTower();
  const std::vector<int> order = {0, 1, 2, 3, 4, 5, 6};
  const Sim3d truth = TrueEnuFromSlam();
  Points slam = ToSlam(enu, order, truth, 0.02, 13);
  slam.push_back(truth.Inverse() * (enu[6] + Eigen::Vector3d(0.0, -0.08, -0.06)));
  const ObjectMatch m = MatchObjects(slam, enu, ObjectMatchingOptions());
  EXPECT_FALSE(m.ambiguous) << m.reason;
  ASSERT_TRUE(m.ok()) << m.reason;
  ASSERT_EQ(m.pairs.size(), 7u);
  for (const auto& [s, e] : m.pairs) {
    ASSERT_LT(s, 7) << "the farther copy was paired";
    EXPECT_EQ(e, order[s]) << "slam " << s;
  }
}

TEST(ObjectMatching, RandomLayoutWithGhostsMissingAndFifteenObjects) {
  // 15 surveyed objects in a 12 x 12 x 20 m box; SLAM maps 12 of them and
  // adds 3 ghosts: 455 SLAM triangles, exhaustively.
  Rng rng(3);
  Points enu;
  for (int i = 0; i < 15; ++i)
    enu.emplace_back(rng.Uniform(-6, 6), rng.Uniform(-6, 6), rng.Uniform(0, 20));
  const std::vector<int> order = {14, 3, 7, 0, 9, 12, 1, 5, 10, 2, 8, 11};
  const Sim3d truth = TrueEnuFromSlam();
  Points slam = ToSlam(enu, order, truth, 0.02, 5);
  for (int g = 0; g < 3; ++g)
    slam.push_back(truth.Inverse() * Eigen::Vector3d(rng.Uniform(-6, 6),
                                                     rng.Uniform(-6, 6),
                                                     rng.Uniform(0, 20)));
  const auto start = std::chrono::steady_clock::now();
  const ObjectMatch m = MatchObjects(slam, enu, ObjectMatchingOptions());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
          .count();
  std::printf("15 SLAM x 15 surveyed objects: %.1f ms, %zu pairs, rms %.4f m\n", ms,
              m.pairs.size(), m.rms_m);
  ASSERT_TRUE(m.ok()) << m.reason;
  ASSERT_EQ(m.pairs.size(), order.size());
  for (const auto& [s, e] : m.pairs) {
    ASSERT_LT(s, static_cast<int>(order.size())) << "a ghost was paired";
    EXPECT_EQ(e, order[s]);
  }
}

TEST(ObjectMatching, RotationallySymmetricLayoutIsAmbiguous) {
  const Sim3d truth = TrueEnuFromSlam();
  const Points circuit = DoubleCircuit();
  const ObjectMatch m = MatchObjects(ToSlam(circuit, {0, 1, 2, 3, 4, 5}, truth, 0.02, 1),
                                     circuit, ObjectMatchingOptions());
  EXPECT_TRUE(m.ambiguous);
  EXPECT_FALSE(m.ok());
  EXPECT_NE(m.reason.find("ambiguous"), std::string::npos) << m.reason;
  EXPECT_EQ(m.pairs.size(), 6u);  // the best answer still comes with it
  std::printf("double circuit: %s\n", m.reason.c_str());

  // The miniature tower without its peak string is symmetric too; with the
  // peak string it is not (the first test).
  const Points tower = MiniatureTower();
  const ObjectMatch no_peak = MatchObjects(
      ToSlam(tower, {0, 1, 3, 4, 5, 6}, truth, 0.02, 2), tower, ObjectMatchingOptions());
  EXPECT_TRUE(no_peak.ambiguous) << no_peak.reason;
  std::printf("miniature without its peak string: %s\n", no_peak.reason.c_str());
}

TEST(ObjectMatching, MirrorImageIsNotASolution) {
  // The mirror image (east -> west) of a chiral layout: any three points
  // match their mirror by a proper rotation, but not the whole layout.
  Rng rng(9);
  Points enu;
  for (int i = 0; i < 8; ++i)
    enu.emplace_back(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(0, 10));
  Points mirrored = enu;
  for (Eigen::Vector3d& p : mirrored) p.x() = -p.x();
  const ObjectMatch m =
      MatchObjects(ToSlam(mirrored, {0, 1, 2, 3, 4, 5, 6, 7}, TrueEnuFromSlam(), 0.0, 1),
                   enu, ObjectMatchingOptions());
  std::printf("mirror: %zu pairs, ok %d, %s\n", m.pairs.size(), m.ok(), m.reason.c_str());
  EXPECT_LT(m.pairs.size(), 5u);
  EXPECT_FALSE(m.ok());
  EXPECT_NE(m.reason.find("explains only"), std::string::npos) << m.reason;
}

TEST(ObjectMatching, ScaleBoundsExcludeOrAdmit) {
  const Points enu = MiniatureTower();
  const Points slam = ToSlam(enu, {0, 1, 2, 3, 4, 5, 6}, TrueEnuFromSlam(), 0.02, 4);
  ObjectMatchingOptions options;
  options.min_scale = 2.0;
  options.max_scale = 3.0;
  EXPECT_TRUE(MatchObjects(slam, enu, options).ok());
  options.min_scale = 0.5;
  options.max_scale = 1.5;  // the true 2.4 is outside
  const ObjectMatch m = MatchObjects(slam, enu, options);
  EXPECT_FALSE(m.ok());
  EXPECT_FALSE(m.reason.empty());
  std::printf("scale outside the bounds: %s\n", m.reason.c_str());
}

TEST(ObjectMatching, FewerThanThreeObjectsFailsWithReason) {
  const Points enu = MiniatureTower();
  const Points slam = ToSlam(enu, {0, 1}, TrueEnuFromSlam(), 0.0, 1);
  const ObjectMatch m = MatchObjects(slam, enu, ObjectMatchingOptions());
  EXPECT_FALSE(m.ok());
  EXPECT_TRUE(m.pairs.empty());
  EXPECT_NE(m.reason.find("at least 3"), std::string::npos) << m.reason;
  const ObjectMatch m2 = MatchObjects(ToSlam(enu, {0, 1, 2}, TrueEnuFromSlam(), 0.0, 1),
                                      {enu[0], enu[1]}, ObjectMatchingOptions());
  EXPECT_FALSE(m2.ok());
  EXPECT_NE(m2.reason.find("2 surveyed"), std::string::npos) << m2.reason;
}

TEST(ObjectMatching, CollinearObjectsAreReportedNotTrusted) {
  // Three strings hanging one above another: the rotation about their line
  // is free, so no answer can be trusted.
  const Points enu = {{0, 0, 10}, {0.02, 0, 14}, {0, 0.01, 19}, {0, 0, 25}};
  const ObjectMatch m = MatchObjects(ToSlam(enu, {0, 1, 2, 3}, TrueEnuFromSlam(), 0.0, 1),
                                     enu, ObjectMatchingOptions());
  EXPECT_FALSE(m.ok());
  EXPECT_FALSE(m.reason.empty());
}

TEST(Sim3Fit, RecoversAnExactSimilarityAndKeepsRotationsProper) {
  const Sim3d truth = TrueEnuFromSlam();
  const Points from = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}};
  Points to;
  for (const Eigen::Vector3d& p : from) to.push_back(truth * p);
  const Sim3d fit = FitSim3(from, to);
  EXPECT_NEAR(fit.scale, truth.scale, 1e-9);
  EXPECT_NEAR(RotationErrorDeg(fit, truth), 0.0, 1e-6);
  EXPECT_NEAR((fit.translation - truth.translation).norm(), 0.0, 1e-9);
  // A mirrored target still gives a proper rotation.
  for (Eigen::Vector3d& p : to) p.x() = -p.x();
  EXPECT_NEAR(FitSim3(from, to).rotation.toRotationMatrix().determinant(), 1.0, 1e-9);
}

}  // namespace
}  // namespace ptisim::slam
