#include "slam/optim/sim3_optimizer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "tests/slam/optim/synthetic_scene.h"

namespace ptisim::slam {
namespace {

struct LoopPair {
  Camera camera;
  Sim3d cam1_from_cam2;  // the truth
  std::vector<Sim3Match> matches;
};

// Two keyframes seeing the same points; keyframe 2's map has drifted to
// scale 1/1.4 of keyframe 1's, so cam1_from_cam2 is a similarity of scale 1.4.
LoopPair MakeLoopPair(int num_points, double noise_px, uint64_t seed,
                      double arc_deg = testing::SyntheticSceneOptions().arc_deg) {
  testing::SyntheticSceneOptions o;
  o.num_cameras = 2;
  o.arc_deg = arc_deg;
  o.num_points = num_points;
  o.noise_px = noise_px;
  o.max_octave = 3;
  o.seed = seed;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(o);
  constexpr double kMap2Scale = 1.0 / 1.4;
  LoopPair pair;
  pair.camera = scene.camera;
  const Rigid3d& c1 = scene.cam_from_world[0];
  const Rigid3d& c2 = scene.cam_from_world[1];
  const Rigid3d cam1_from_cam2 = c1 * c2.Inverse();
  pair.cam1_from_cam2 =
      Sim3d(1.0 / kMap2Scale, cam1_from_cam2.rotation, cam1_from_cam2.translation);
  // Observations are sorted by point, then camera.
  for (size_t k = 0; k + 1 < scene.observations.size(); ++k) {
    const auto& a = scene.observations[k];
    const auto& b = scene.observations[k + 1];
    if (a.point != b.point || a.camera != 0 || b.camera != 1) continue;
    const Eigen::Vector3d& x = scene.points_world[a.point];
    pair.matches.push_back({c1 * x, kMap2Scale * (c2 * x), a.pixel, b.pixel,
                            1.0 / a.inv_sigma2, 1.0 / b.inv_sigma2});
  }
  return pair;
}

Sim3d PerturbSim3(const Sim3d& s, uint64_t seed) {
  Rng rng(seed);
  return Sim3d(s.scale * 1.1,
               testing::RandomRotation(2.0 * M_PI / 180.0, &rng) * s.rotation,
               s.translation + Eigen::Vector3d(0.2, -0.1, 0.15));
}

TEST(OptimizeSim3, RecoversPerturbedSimilarity) {
  const LoopPair pair = MakeLoopPair(150, 0.0, 1);
  ASSERT_GT(pair.matches.size(), 100u);
  Sim3d estimate = PerturbSim3(pair.cam1_from_cam2, 2);
  const Sim3OptimizerSummary summary =
      OptimizeSim3(Sim3OptimizerOptions(), pair.camera, pair.matches, &estimate);
  EXPECT_TRUE(summary.success);
  EXPECT_EQ(summary.num_inliers, static_cast<int>(pair.matches.size()));
  EXPECT_NEAR(estimate.scale, pair.cam1_from_cam2.scale, 1e-6);
  EXPECT_LT(estimate.rotation.angularDistance(pair.cam1_from_cam2.rotation), 1e-6);
  EXPECT_LT((estimate.translation - pair.cam1_from_cam2.translation).norm(), 1e-6);
  EXPECT_GT(summary.initial_rms_px, 5.0);
  EXPECT_LT(summary.final_rms_px, 1e-6);
  EXPECT_FALSE(summary.scale_held);
}

// The loop keyframe seen again from its own place: camera 2 turned 3 degrees
// about camera 1's centre, its map at scale 1/1.4. Points 2-6 m ahead.
LoopPair MakeCoincidentPair(int num_points, double noise_px, uint64_t seed) {
  Rng rng(seed);
  LoopPair pair;
  pair.camera = Camera::FromFov(640, 480, 70.0);
  const Eigen::Quaterniond cam1_from_cam2(
      Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  constexpr double kMap2Scale = 1.0 / 1.4;
  pair.cam1_from_cam2 = Sim3d(1.0 / kMap2Scale, cam1_from_cam2, Eigen::Vector3d::Zero());
  while (static_cast<int>(pair.matches.size()) < num_points) {
    const Eigen::Vector3d x1(rng.Uniform(-2, 2), rng.Uniform(-1.5, 1.5),
                             rng.Uniform(2, 6));
    const Eigen::Vector3d x2 = cam1_from_cam2.conjugate() * x1;
    const auto pixel1 = pair.camera.ImgFromCam(x1);
    const auto pixel2 = pair.camera.ImgFromCam(x2);
    if (!pixel1 || !pixel2 || !pair.camera.InImage(*pixel1, 1.0) ||
        !pair.camera.InImage(*pixel2, 1.0))
      continue;
    const Eigen::Vector2d noise1(rng.Normal(0.0, noise_px), rng.Normal(0.0, noise_px));
    const Eigen::Vector2d noise2(rng.Normal(0.0, noise_px), rng.Normal(0.0, noise_px));
    pair.matches.push_back(
        {x1, kMap2Scale * x2, *pixel1 + noise1, *pixel2 + noise2, 1.0, 1.0});
  }
  return pair;
}

// Reprojection cannot tell the scale there, so the 3-D/3-D estimate's scale
// is kept and the rest refined.
TEST(OptimizeSim3, CoincidingCentresKeepTheInputScale) {
  const LoopPair pair = MakeCoincidentPair(150, 0.5, 11);
  Rng rng(12);
  const Sim3d start(
      pair.cam1_from_cam2.scale * 1.05,
      testing::RandomRotation(1.0 * M_PI / 180.0, &rng) * pair.cam1_from_cam2.rotation,
      Eigen::Vector3d(0.01, -0.005, 0.008));
  Sim3d estimate = start;
  const Sim3OptimizerSummary summary =
      OptimizeSim3(Sim3OptimizerOptions(), pair.camera, pair.matches, &estimate);
  EXPECT_TRUE(summary.success);
  EXPECT_TRUE(summary.scale_held);
  EXPECT_EQ(estimate.scale, start.scale);
  EXPECT_LT(estimate.rotation.angularDistance(pair.cam1_from_cam2.rotation), 2e-3);
  EXPECT_LT(summary.final_rms_px, summary.initial_rms_px);

  // Free, the scale wanders (this is the degenerate case the hold is for)...
  Sim3OptimizerOptions free;
  free.min_baseline_ratio = 0.0;
  free.max_scale_ratio = 1e9;
  Sim3d wandering = start;
  EXPECT_FALSE(OptimizeSim3(free, pair.camera, pair.matches, &wandering).scale_held);
  EXPECT_GT(std::abs(std::log(wandering.scale / start.scale)), std::log(1.5));
  // ... and without the baseline rule, the wander check alone holds it.
  Sim3OptimizerOptions wander_only;
  wander_only.min_baseline_ratio = 0.0;
  Sim3d caught = start;
  EXPECT_TRUE(OptimizeSim3(wander_only, pair.camera, pair.matches, &caught).scale_held);
  EXPECT_EQ(caught.scale, start.scale);
}

TEST(OptimizeSim3, FlagsWrongMatches) {
  LoopPair pair = MakeLoopPair(150, 0.5, 3);
  // Every seventh match pairs point 1 with another match's point 2.
  std::vector<bool> wrong(pair.matches.size(), false);
  for (size_t i = 0; i + 30 < pair.matches.size(); i += 7) {
    std::swap(pair.matches[i].point2_cam2, pair.matches[i + 30].point2_cam2);
    std::swap(pair.matches[i].pixel2, pair.matches[i + 30].pixel2);
    wrong[i] = wrong[i + 30] = true;
  }
  Sim3d estimate = PerturbSim3(pair.cam1_from_cam2, 4);
  const Sim3OptimizerSummary summary =
      OptimizeSim3(Sim3OptimizerOptions(), pair.camera, pair.matches, &estimate);
  ASSERT_TRUE(summary.success);
  int right = 0, right_inliers = 0;
  for (size_t i = 0; i < wrong.size(); ++i) {
    if (wrong[i]) {
      // A swapped pair whose pixels happen to lie close could pass; these do not.
      EXPECT_FALSE(summary.inlier[i]) << "match " << i;
    } else {
      ++right;
      right_inliers += summary.inlier[i];
    }
  }
  EXPECT_GT(right_inliers, 0.95 * right);
  EXPECT_NEAR(estimate.scale, pair.cam1_from_cam2.scale, 0.01);
  EXPECT_LT(estimate.rotation.angularDistance(pair.cam1_from_cam2.rotation), 2e-3);
}

TEST(OptimizeSim3, FixedScaleStaysFixed) {
  const LoopPair pair = MakeLoopPair(100, 0.0, 5);
  Sim3d estimate = PerturbSim3(pair.cam1_from_cam2, 6);
  const double start_scale = estimate.scale;
  Sim3OptimizerOptions options;
  options.fix_scale = true;
  OptimizeSim3(options, pair.camera, pair.matches, &estimate);
  EXPECT_EQ(estimate.scale, start_scale);
}

TEST(OptimizeSim3, TooFewInliersFailsAndKeepsInput) {
  const LoopPair pair = MakeLoopPair(150, 0.0, 7);
  const std::vector<Sim3Match> few(pair.matches.begin(), pair.matches.begin() + 8);
  Sim3d estimate = PerturbSim3(pair.cam1_from_cam2, 8);
  const Sim3d start = estimate;
  const Sim3OptimizerSummary summary =
      OptimizeSim3(Sim3OptimizerOptions(), pair.camera, few, &estimate);
  EXPECT_FALSE(summary.success);
  EXPECT_EQ(summary.num_inliers, 0);
  EXPECT_EQ(estimate.scale, start.scale);
  EXPECT_EQ((estimate.translation - start.translation).norm(), 0.0);
}

TEST(OptimizeSim3, IsDeterministic) {
  const LoopPair pair = MakeLoopPair(150, 0.5, 9);
  Sim3d a = PerturbSim3(pair.cam1_from_cam2, 10), b = a;
  const Sim3OptimizerSummary sa =
      OptimizeSim3(Sim3OptimizerOptions(), pair.camera, pair.matches, &a);
  const Sim3OptimizerSummary sb =
      OptimizeSim3(Sim3OptimizerOptions(), pair.camera, pair.matches, &b);
  EXPECT_EQ(sa.inlier, sb.inlier);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(std::memcmp(a.rotation.coeffs().data(), b.rotation.coeffs().data(),
                        4 * sizeof(double)),
            0);
  EXPECT_EQ(std::memcmp(a.translation.data(), b.translation.data(), 3 * sizeof(double)),
            0);
}

}  // namespace
}  // namespace ptisim::slam
