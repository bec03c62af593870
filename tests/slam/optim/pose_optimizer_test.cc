#include "slam/optim/pose_optimizer.h"

#include <algorithm>
#include <cstring>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "tests/slam/optim/synthetic_scene.h"

namespace ptisim::slam {
namespace {

using testing::MakeSyntheticScene;
using testing::SyntheticScene;
using testing::SyntheticSceneOptions;

// The observations of camera `c` as 2D-3D matches.
std::vector<PoseObservation> MatchesOf(const SyntheticScene& scene, int c) {
  std::vector<PoseObservation> matches;
  for (const auto& obs : scene.observations) {
    if (obs.camera != c) continue;
    matches.push_back({scene.points_world[obs.point], obs.pixel, obs.inv_sigma2});
  }
  return matches;
}

SyntheticScene OneCameraScene(int num_points, double noise_px, uint64_t seed) {
  SyntheticSceneOptions o;
  o.num_cameras = 1;
  o.num_points = num_points;
  o.noise_px = noise_px;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

TEST(OptimizePose, RecoversPerturbedPoseFromNoiselessData) {
  const SyntheticScene scene = OneCameraScene(300, 0.0, 1);
  const std::vector<PoseObservation> matches = MatchesOf(scene, 0);
  ASSERT_EQ(matches.size(), 300u);
  const Rigid3d truth = scene.cam_from_world[0];
  Rng rng(2);
  Rigid3d pose = testing::Perturb(truth, 3.0 * M_PI / 180.0, 0.3, &rng);
  std::vector<bool> inlier;
  const PoseOptimizerSummary summary =
      OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &pose, &inlier);
  EXPECT_LT(testing::RotationError(pose, truth), 1e-6);
  EXPECT_LT((pose.translation - truth.translation).norm(), 1e-6);
  EXPECT_EQ(summary.num_inliers, 300);
  EXPECT_EQ(std::count(inlier.begin(), inlier.end(), true), 300);
  EXPECT_GT(summary.initial_rms_px, 5.0);
  EXPECT_LT(summary.final_rms_px, 1e-6);
  EXPECT_GT(summary.iterations, 0);
}

TEST(OptimizePose, FlagsInjectedOutliersAndKeepsAccuracy) {
  const SyntheticScene scene = OneCameraScene(300, 1.0, 3);
  std::vector<PoseObservation> matches = MatchesOf(scene, 0);
  // Every fifth match is wrong by 15-40 px in a random direction.
  Rng rng(4);
  std::vector<bool> injected(matches.size(), false);
  for (size_t i = 0; i < matches.size(); i += 5) {
    const double angle = rng.Uniform(0, 2 * M_PI);
    matches[i].pixel +=
        rng.Uniform(15, 40) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    injected[i] = true;
  }
  const Rigid3d truth = scene.cam_from_world[0];
  Rigid3d pose = testing::Perturb(truth, 2.0 * M_PI / 180.0, 0.2, &rng);
  std::vector<bool> inlier;
  const PoseOptimizerSummary summary =
      OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &pose, &inlier);
  int clean = 0, clean_inliers = 0;
  for (size_t i = 0; i < matches.size(); ++i) {
    // A 15 px error is chi2 >= 15^2 / 1.2^14 = 17.4 > 5.991 even at octave 7.
    if (injected[i]) {
      EXPECT_FALSE(inlier[i]) << "outlier " << i;
    } else {
      ++clean;
      clean_inliers += inlier[i];
    }
  }
  // chi2(2) > 5.991 happens for 5% of clean matches.
  EXPECT_GT(clean_inliers, 0.9 * clean);
  EXPECT_EQ(summary.num_inliers, clean_inliers);
  EXPECT_LT(testing::RotationError(pose, truth), 0.1 * M_PI / 180.0);
  EXPECT_LT((pose.translation - truth.translation).norm(), 0.02);
  EXPECT_LT(summary.final_rms_px, 3.0);
}

TEST(OptimizePose, PointBehindCameraIsAnOutlier) {
  const SyntheticScene scene = OneCameraScene(50, 0.0, 5);
  std::vector<PoseObservation> matches = MatchesOf(scene, 0);
  const Rigid3d truth = scene.cam_from_world[0];
  // Mirror the first point through the camera centre: behind, same ray.
  const Rigid3d world_from_cam = truth.Inverse();
  matches[0].point_world = world_from_cam * (-(truth * matches[0].point_world));
  Rigid3d pose = truth;
  std::vector<bool> inlier;
  const PoseOptimizerSummary summary =
      OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &pose, &inlier);
  EXPECT_FALSE(inlier[0]);
  EXPECT_EQ(summary.num_inliers, static_cast<int>(matches.size()) - 1);
  EXPECT_LT((pose.translation - truth.translation).norm(), 1e-9);
}

TEST(OptimizePose, TooFewObservationsLeavePoseUnchanged) {
  const SyntheticScene scene = OneCameraScene(2, 0.0, 6);
  const std::vector<PoseObservation> matches = MatchesOf(scene, 0);
  Rng rng(7);
  const Rigid3d start = testing::Perturb(scene.cam_from_world[0], 0.01, 0.01, &rng);
  Rigid3d pose = start;
  std::vector<bool> inlier;
  const PoseOptimizerSummary summary =
      OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &pose, &inlier);
  EXPECT_EQ(summary.iterations, 0);
  EXPECT_EQ(inlier.size(), matches.size());
  EXPECT_EQ(
      std::memcmp(pose.translation.data(), start.translation.data(), 3 * sizeof(double)),
      0);
  EXPECT_EQ(std::memcmp(pose.rotation.coeffs().data(), start.rotation.coeffs().data(),
                        4 * sizeof(double)),
            0);
}

TEST(OptimizePose, IsDeterministic) {
  const SyntheticScene scene = OneCameraScene(300, 1.0, 8);
  const std::vector<PoseObservation> matches = MatchesOf(scene, 0);
  Rng rng(9);
  const Rigid3d start = testing::Perturb(scene.cam_from_world[0], 0.05, 0.3, &rng);
  Rigid3d a = start, b = start;
  std::vector<bool> inlier_a, inlier_b;
  OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &a, &inlier_a);
  OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &b, &inlier_b);
  EXPECT_EQ(std::memcmp(a.rotation.coeffs().data(), b.rotation.coeffs().data(),
                        4 * sizeof(double)),
            0);
  EXPECT_EQ(std::memcmp(a.translation.data(), b.translation.data(), 3 * sizeof(double)),
            0);
  EXPECT_EQ(inlier_a, inlier_b);
}

TEST(PoseOptimizerOptions, CheckRejectsBadValues) {
  EXPECT_TRUE(PoseOptimizerOptions().Check());
  PoseOptimizerOptions o;
  o.rounds = 0;
  EXPECT_FALSE(o.Check());
  o = PoseOptimizerOptions();
  o.chi2_threshold = -1;
  EXPECT_FALSE(o.Check());
}

}  // namespace
}  // namespace ptisim::slam
