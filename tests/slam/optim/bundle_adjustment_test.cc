#include "slam/optim/bundle_adjustment.h"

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

SyntheticScene Scene(double noise_px, uint64_t seed) {
  SyntheticSceneOptions o;
  o.num_cameras = 6;
  o.num_points = 200;
  o.noise_px = noise_px;
  o.seed = seed;
  return MakeSyntheticScene(o);
}

// The scene as a BA problem with the first `num_fixed` cameras fixed.
BaProblem ToProblem(const SyntheticScene& scene, int num_fixed) {
  BaProblem problem;
  problem.cam_from_world = scene.cam_from_world;
  problem.points_world = scene.points_world;
  for (size_t c = 0; c < scene.cam_from_world.size(); ++c) {
    problem.camera_fixed.push_back(static_cast<int>(c) < num_fixed);
  }
  for (const auto& obs : scene.observations) {
    problem.observations.push_back({obs.camera, obs.point, obs.pixel, obs.inv_sigma2});
  }
  return problem;
}

// Moves free cameras by (angle_rad, offset_m) and every point by offset_m.
void PerturbProblem(double angle_rad, double offset_m, uint64_t seed,
                    BaProblem* problem) {
  Rng rng(seed);
  for (size_t c = 0; c < problem->cam_from_world.size(); ++c) {
    if (problem->camera_fixed[c]) continue;
    problem->cam_from_world[c] =
        testing::Perturb(problem->cam_from_world[c], angle_rad, offset_m, &rng);
  }
  for (Eigen::Vector3d& point : problem->points_world) {
    point += offset_m * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) /
             std::sqrt(3.0);
  }
}

// RMS pixel error of `problem`'s observations at the given geometry.
double RmsPx(const Camera& camera, const BaProblem& problem) {
  double sum_sq = 0.0;
  for (const BaObservation& obs : problem.observations) {
    const Eigen::Vector2d pixel = *camera.ImgFromCam(problem.cam_from_world[obs.camera] *
                                                     problem.points_world[obs.point]);
    sum_sq += (pixel - obs.pixel).squaredNorm();
  }
  return std::sqrt(sum_sq / problem.observations.size());
}

double MeanPointError(const BaProblem& a, const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) sum += (a.points_world[i] - truth[i]).norm();
  return sum / truth.size();
}

TEST(BundleAdjust, ReducesErrorToNoiseLevelAndRecoversStructure) {
  const SyntheticScene scene = Scene(0.5, 1);
  const BaProblem truth = ToProblem(scene, 2);
  const double noise_rms_px = RmsPx(scene.camera, truth);  // error of the true geometry
  BaProblem problem = truth;
  PerturbProblem(1.0 * M_PI / 180.0, 0.1, 2, &problem);
  const double initial_point_error = MeanPointError(problem, scene.points_world);

  const BaSummary summary =
      BundleAdjust(BundleAdjustmentOptions(), scene.camera, &problem);
  // The least-squares optimum of the noisy data, reached from the truth.
  BaProblem optimum = truth;
  BundleAdjustmentOptions long_run;
  long_run.max_iterations = 50;
  BundleAdjust(long_run, scene.camera, &optimum);

  EXPECT_GT(summary.initial_rms_px, 3.0 * noise_rms_px);
  // Least squares over the noisy pixels ends at about the truth's error.
  EXPECT_LT(summary.final_rms_px, 1.02 * noise_rms_px);
  EXPECT_GT(summary.final_rms_px, 0.8 * noise_rms_px);
  EXPECT_GT(summary.num_inliers, 0.9 * problem.observations.size());
  // Two fixed cameras fix the gauge, scale included: compare directly. The
  // structure is as good as the noise allows (the optimum's error) ...
  const double point_error = MeanPointError(problem, scene.points_world);
  EXPECT_LT(point_error, 0.5 * initial_point_error);
  EXPECT_LT(point_error, 1.1 * MeanPointError(optimum, scene.points_world));
  // ... and is that optimum.
  EXPECT_LT(MeanPointError(problem, optimum.points_world), 0.05 * point_error);
  for (int c = 2; c < 6; ++c) {
    EXPECT_LT(
        (problem.cam_from_world[c].translation - optimum.cam_from_world[c].translation)
            .norm(),
        1e-3);
    EXPECT_LT(
        testing::RotationError(problem.cam_from_world[c], optimum.cam_from_world[c]),
        1e-4);
  }
  // Fixed cameras have not moved by a single bit.
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(
        std::memcmp(problem.cam_from_world[c].rotation.coeffs().data(),
                    truth.cam_from_world[c].rotation.coeffs().data(), 4 * sizeof(double)),
        0);
    EXPECT_EQ(std::memcmp(problem.cam_from_world[c].translation.data(),
                          truth.cam_from_world[c].translation.data(), 3 * sizeof(double)),
              0);
  }
}

TEST(BundleAdjust, FullBaWithFirstCameraFixedRecoversStructureUpToScale) {
  const SyntheticScene scene = Scene(0.0, 3);
  BaProblem problem = ToProblem(scene, 1);
  PerturbProblem(0.5 * M_PI / 180.0, 0.05, 4, &problem);
  BundleAdjustmentOptions options;
  options.max_iterations = 50;
  const BaSummary summary = BundleAdjust(options, scene.camera, &problem);
  EXPECT_LT(summary.final_rms_px, 1e-5);
  EXPECT_EQ(summary.num_inliers, static_cast<int>(problem.observations.size()));
  // Camera 0 fixes rotation and position; only a scale about its centre is free.
  const Eigen::Vector3d c0 = scene.cam_from_world[0].Inverse().translation;
  const Eigen::Vector3d c1_true = scene.cam_from_world[1].Inverse().translation;
  const Eigen::Vector3d c1 = problem.cam_from_world[1].Inverse().translation;
  const double scale = (c1 - c0).norm() / (c1_true - c0).norm();
  EXPECT_NEAR(scale, 1.0, 0.05);
  for (size_t i = 0; i < scene.points_world.size(); ++i) {
    const Eigen::Vector3d expected = c0 + scale * (scene.points_world[i] - c0);
    EXPECT_LT((problem.points_world[i] - expected).norm(), 1e-5) << "point " << i;
  }
}

// One fixed camera leaves a scale about it free; a scale anchor takes that
// freedom away and nothing else: the anchor keeps its distance to the origin
// exactly and the solution is still the truth up to a scale about camera 0.
TEST(BundleAdjust, ScaleAnchorHoldsOnlyTheScale) {
  const SyntheticScene scene = Scene(0.0, 3);
  BaProblem problem = ToProblem(scene, 1);
  PerturbProblem(0.5 * M_PI / 180.0, 0.05, 4, &problem);
  problem.scale_anchor = 3;
  const double anchor_norm = problem.cam_from_world[3].translation.norm();
  BundleAdjustmentOptions options;
  options.max_iterations = 50;
  const BaSummary summary = BundleAdjust(options, scene.camera, &problem);
  EXPECT_LT(summary.final_rms_px, 1e-5);
  EXPECT_NEAR(problem.cam_from_world[3].translation.norm(), anchor_norm, 1e-9);
  const Eigen::Vector3d c0 = scene.cam_from_world[0].Inverse().translation;
  const Eigen::Vector3d c1_true = scene.cam_from_world[1].Inverse().translation;
  const Eigen::Vector3d c1 = problem.cam_from_world[1].Inverse().translation;
  const double scale = (c1 - c0).norm() / (c1_true - c0).norm();
  for (size_t i = 0; i < scene.points_world.size(); ++i) {
    const Eigen::Vector3d expected = c0 + scale * (scene.points_world[i] - c0);
    EXPECT_LT((problem.points_world[i] - expected).norm(), 1e-5) << "point " << i;
  }
}

TEST(BundleAdjust, RemovesInjectedOutliersAndPointsBehind) {
  const SyntheticScene scene = Scene(0.5, 5);
  BaProblem problem = ToProblem(scene, 2);
  Rng rng(6);
  std::vector<bool> injected(problem.observations.size(), false);
  for (size_t i = 3; i < problem.observations.size(); i += 20) {
    const double angle = rng.Uniform(0, 2 * M_PI);
    problem.observations[i].pixel +=
        rng.Uniform(20, 40) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    injected[i] = true;
  }
  // One more point placed behind camera 2 (on the same ray, so same pixel).
  const Rigid3d& cam2 = problem.cam_from_world[2];
  problem.points_world.push_back(cam2.Inverse() *
                                 (-(cam2 * Eigen::Vector3d(0.3, 0.2, 0.1))));
  const Eigen::Vector2d pixel =
      *scene.camera.ImgFromCam(cam2 * Eigen::Vector3d(0.3, 0.2, 0.1));
  problem.observations.push_back(
      {2, static_cast<int>(problem.points_world.size()) - 1, pixel, 1});
  injected.push_back(true);
  PerturbProblem(0.5 * M_PI / 180.0, 0.05, 7, &problem);

  const BaSummary summary =
      BundleAdjust(BundleAdjustmentOptions(), scene.camera, &problem);
  int clean = 0, clean_inliers = 0;
  for (size_t i = 0; i < injected.size(); ++i) {
    if (injected[i]) {
      EXPECT_FALSE(summary.inlier[i]) << "outlier " << i;
    } else {
      ++clean;
      clean_inliers += summary.inlier[i];
    }
  }
  EXPECT_GT(clean_inliers, 0.9 * clean);
  EXPECT_LT(summary.final_rms_px, 1.5);
  // The structure is as good as BA on the same data without outliers gives.
  BaProblem without_outliers = ToProblem(scene, 2);
  BundleAdjust(BundleAdjustmentOptions(), scene.camera, &without_outliers);
  EXPECT_LT(MeanPointError(problem, scene.points_world),
            1.2 * MeanPointError(without_outliers, scene.points_world));
}

TEST(BundleAdjust, PointSeenOnlyByFixedCamerasIsOptimised) {
  const SyntheticScene scene = Scene(0.0, 8);
  BaProblem problem = ToProblem(scene, 6);  // every camera fixed
  problem.points_world[0] += Eigen::Vector3d(0.05, -0.03, 0.02);
  BundleAdjustmentOptions options;
  options.remove_outliers_and_refine = false;
  BundleAdjust(options, scene.camera, &problem);
  EXPECT_LT((problem.points_world[0] - scene.points_world[0]).norm(), 1e-6);
}

TEST(BundleAdjust, IsDeterministic) {
  const SyntheticScene scene = Scene(0.5, 9);
  BaProblem a = ToProblem(scene, 1);
  PerturbProblem(0.5 * M_PI / 180.0, 0.05, 10, &a);
  BaProblem b = a;
  const BaSummary sa = BundleAdjust(BundleAdjustmentOptions(), scene.camera, &a);
  const BaSummary sb = BundleAdjust(BundleAdjustmentOptions(), scene.camera, &b);
  EXPECT_EQ(sa.inlier, sb.inlier);
  EXPECT_EQ(sa.iterations, sb.iterations);
  for (size_t c = 0; c < a.cam_from_world.size(); ++c) {
    EXPECT_EQ(
        std::memcmp(a.cam_from_world[c].rotation.coeffs().data(),
                    b.cam_from_world[c].rotation.coeffs().data(), 4 * sizeof(double)),
        0);
    EXPECT_EQ(std::memcmp(a.cam_from_world[c].translation.data(),
                          b.cam_from_world[c].translation.data(), 3 * sizeof(double)),
              0);
  }
  EXPECT_EQ(std::memcmp(a.points_world.data(), b.points_world.data(),
                        a.points_world.size() * sizeof(Eigen::Vector3d)),
            0);
}

TEST(BundleAdjustDeathTest, NeedsAFixedCamera) {
  const SyntheticScene scene = Scene(0.0, 11);
  BaProblem problem = ToProblem(scene, 0);
  EXPECT_DEATH(BundleAdjust(BundleAdjustmentOptions(), scene.camera, &problem),
               "fixed camera");
}

}  // namespace
}  // namespace ptisim::slam
