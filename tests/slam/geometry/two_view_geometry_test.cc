#include "slam/geometry/two_view_geometry.h"

#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/slam/geometry/synthetic_two_view.h"

namespace ptisim::slam {
namespace {

using testing::AngleDeg;
using testing::MotionFromCenter;
using testing::RadToDeg;
using testing::TwoViewScene;

// Camera 2 one unit to the side (and a little forward/up), turned 8 degrees.
const Rigid3d kMotion =
    MotionFromCenter(Eigen::Vector3d(1.0, 0.1, 0.2), 8.0, Eigen::Vector3d(0.2, 1.0, 0.1));

TwoViewOptions Options(uint64_t seed = 7) {
  TwoViewOptions options;
  options.seed = seed;
  return options;
}

double RotationErrorDeg(const TwoViewResult& r, const Rigid3d& truth) {
  return RadToDeg(r.cam2_from_cam1.rotation.angularDistance(truth.rotation));
}

// Median over triangulated inlier pairs of |p * |t_true| - p_true| / |p_true|:
// the result is at |t| = 1, the truth at |t_true|.
double MedianRelativePointError(const TwoViewResult& r, const TwoViewScene& scene) {
  const double scale = scene.cam2_from_cam1.translation.norm();
  std::vector<double> errors;
  for (size_t i = 0; i < scene.points_cam1.size(); ++i) {
    if (!r.points_cam1[i] || scene.outlier[i]) continue;
    const Eigen::Vector3d& truth = scene.points_cam1[i];
    errors.push_back((scale * *r.points_cam1[i] - truth).norm() / truth.norm());
  }
  if (errors.empty()) return 1e9;
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  return errors[errors.size() / 2];
}

TEST(InitializeTwoView, GeneralSceneChoosesFundamentalAndRecoversMotion) {
  Rng rng(11);
  const TwoViewScene scene = testing::MakeCloudScene(kMotion, 300, &rng);
  TwoViewStatus status;
  const auto result =
      InitializeTwoView(Options(), scene.camera, scene.pixels1, scene.pixels2, &status);
  ASSERT_TRUE(result.has_value()) << TwoViewStatusName(status);
  EXPECT_EQ(status, TwoViewStatus::kSuccess);
  EXPECT_EQ(result->model, TwoViewResult::kFundamental);
  EXPECT_LT(result->score_ratio, 0.40);
  EXPECT_LT(RotationErrorDeg(*result, kMotion), 0.1);
  EXPECT_LT(AngleDeg(result->cam2_from_cam1.translation, kMotion.translation), 0.5);
  EXPECT_NEAR(result->cam2_from_cam1.translation.norm(), 1.0, 1e-12);
  EXPECT_GE(result->num_triangulated, 290);
  EXPECT_LT(MedianRelativePointError(*result, scene), 1e-6);
  // Baseline 1.03 at depths 4..10: parallax between ~5 and ~15 degrees.
  EXPECT_GT(result->parallax_deg, 4.0);
  EXPECT_LT(result->parallax_deg, 15.0);
}

TEST(InitializeTwoView, NoiseAndOutliersStillRecoverMotionAndFlagOutliers) {
  Rng rng(12);
  TwoViewScene scene = testing::MakeCloudScene(kMotion, 400, &rng);
  testing::AddPixelNoise(1.0, &rng, &scene);
  testing::AddOutliers(0.2, &rng, &scene);
  TwoViewStatus status;
  const auto result =
      InitializeTwoView(Options(), scene.camera, scene.pixels1, scene.pixels2, &status);
  ASSERT_TRUE(result.has_value()) << TwoViewStatusName(status);
  EXPECT_EQ(result->model, TwoViewResult::kFundamental);
  const double rotation_deg = RotationErrorDeg(*result, kMotion);
  const double direction_deg =
      AngleDeg(result->cam2_from_cam1.translation, kMotion.translation);
  int outliers = 0, outliers_flagged = 0, inliers = 0, inliers_kept = 0;
  for (size_t i = 0; i < scene.outlier.size(); ++i) {
    if (scene.outlier[i]) {
      ++outliers;
      outliers_flagged += !result->inlier[i];
    } else {
      ++inliers;
      inliers_kept += result->inlier[i] && result->points_cam1[i].has_value();
    }
  }
  const double point_error = MedianRelativePointError(*result, scene);
  std::printf(
      "1 px + 20%% outliers: rotation %.4f deg, direction %.4f deg, median point "
      "error %.4f, outliers flagged %d/%d, inliers kept %d/%d, ratio %.3f\n",
      rotation_deg, direction_deg, point_error, outliers_flagged, outliers, inliers_kept,
      inliers, result->score_ratio);
  // Over 20 seeds of this scene: rotation 0.05..0.32 deg, direction
  // 0.11..1.18 deg (the Sampson optimum on noise-free inliers is itself
  // 0.05..0.13 deg off: rotation-translation coupling of a 64 deg view).
  EXPECT_LT(rotation_deg, 0.4);
  EXPECT_LT(direction_deg, 1.5);
  EXPECT_LT(point_error, 0.03);
  EXPECT_GE(outliers_flagged, 0.95 * outliers);
  // 1 px in each image puts ~17 % of true pairs outside the 1-dof epipolar
  // gate at sigma 1 (the line distance carries both images' noise).
  EXPECT_GE(inliers_kept, 0.75 * inliers);
}

TEST(InitializeTwoView, PlanarSceneChoosesHomographyAndRecoversMotion) {
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
  for (double noise_px : {0.0, 0.5}) {
    Rng rng(13);
    TwoViewScene scene = testing::MakePlaneScene(kMotion, 300, normal, -6.0, &rng);
    testing::AddPixelNoise(noise_px, &rng, &scene);
    TwoViewStatus status;
    const auto result =
        InitializeTwoView(Options(), scene.camera, scene.pixels1, scene.pixels2, &status);
    ASSERT_TRUE(result.has_value()) << noise_px << " px: " << TwoViewStatusName(status);
    const double rotation_deg = RotationErrorDeg(*result, kMotion);
    const double direction_deg =
        AngleDeg(result->cam2_from_cam1.translation, kMotion.translation);
    std::printf("plane, %.1f px: ratio %.3f, rotation %.4f deg, direction %.4f deg\n",
                noise_px, result->score_ratio, rotation_deg, direction_deg);
    EXPECT_EQ(result->model, TwoViewResult::kHomography) << noise_px << " px";
    EXPECT_LT(rotation_deg, noise_px == 0.0 ? 0.1 : 0.3);
    EXPECT_LT(direction_deg, noise_px == 0.0 ? 0.5 : 2.0);
    EXPECT_LT(MedianRelativePointError(*result, scene), noise_px == 0.0 ? 1e-6 : 0.02);
  }
}

TEST(InitializeTwoView, RefusesPureRotationAndTinyBaseline) {
  const Rigid3d rotation =
      MotionFromCenter(Eigen::Vector3d::Zero(), 6.0, Eigen::Vector3d(0.2, 1.0, 0.1));
  const Rigid3d tiny = MotionFromCenter(Eigen::Vector3d(0.01, 0.0, 0.0), 6.0,
                                        Eigen::Vector3d(0.2, 1.0, 0.1));
  for (const Rigid3d& motion : {rotation, tiny}) {
    for (double noise_px : {0.0, 1.0}) {
      Rng rng(14);
      TwoViewScene scene = testing::MakeCloudScene(motion, 200, &rng);
      testing::AddPixelNoise(noise_px, &rng, &scene);
      TwoViewStatus status = TwoViewStatus::kSuccess;
      const auto result = InitializeTwoView(Options(), scene.camera, scene.pixels1,
                                            scene.pixels2, &status);
      EXPECT_FALSE(result.has_value())
          << "baseline " << motion.translation.norm() << ", " << noise_px << " px";
      EXPECT_NE(status, TwoViewStatus::kSuccess);
      std::printf("baseline %.2f, %.0f px noise: refused (%s)\n",
                  motion.translation.norm(), noise_px, TwoViewStatusName(status));
    }
  }
}

TEST(TwoViewOptions, CheckRejectsOutOfRangeFields) {
  EXPECT_TRUE(TwoViewOptions().Check());
  TwoViewOptions bad;
  bad.sigma_px = 0.0;
  EXPECT_FALSE(bad.Check());
  bad = TwoViewOptions();
  bad.homography_ratio = 1.5;
  EXPECT_FALSE(bad.Check());
  bad = TwoViewOptions();
  bad.ransac_iterations = 0;
  EXPECT_FALSE(bad.Check());
}

TEST(InitializeTwoView, RefusesTooFewMatches) {
  Rng rng(15);
  const TwoViewScene scene = testing::MakeCloudScene(kMotion, 40, &rng);
  TwoViewStatus status;
  EXPECT_FALSE(
      InitializeTwoView(Options(), scene.camera, scene.pixels1, scene.pixels2, &status));
  EXPECT_EQ(status, TwoViewStatus::kTooFewMatches);
}

TEST(InitializeTwoView, SameSeedSameResult) {
  Rng rng(16);
  TwoViewScene scene = testing::MakeCloudScene(kMotion, 200, &rng);
  testing::AddPixelNoise(1.0, &rng, &scene);
  testing::AddOutliers(0.2, &rng, &scene);
  const auto a =
      InitializeTwoView(Options(3), scene.camera, scene.pixels1, scene.pixels2);
  const auto b =
      InitializeTwoView(Options(3), scene.camera, scene.pixels1, scene.pixels2);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->cam2_from_cam1.rotation.coeffs(), b->cam2_from_cam1.rotation.coeffs());
  EXPECT_EQ(a->cam2_from_cam1.translation, b->cam2_from_cam1.translation);
  EXPECT_EQ(a->inlier, b->inlier);
  ASSERT_EQ(a->points_cam1.size(), b->points_cam1.size());
  for (size_t i = 0; i < a->points_cam1.size(); ++i) {
    ASSERT_EQ(a->points_cam1[i].has_value(), b->points_cam1[i].has_value());
    if (a->points_cam1[i]) {
      EXPECT_EQ(*a->points_cam1[i], *b->points_cam1[i]);
    }
  }
}

}  // namespace
}  // namespace ptisim::slam
