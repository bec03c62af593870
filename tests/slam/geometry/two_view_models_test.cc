#include "slam/geometry/two_view_models.h"

#include <numeric>

#include <gtest/gtest.h>

#include "tests/slam/geometry/synthetic_two_view.h"

namespace ptisim::slam {
namespace {

using testing::AngleDeg;
using testing::MotionFromCenter;
using testing::RadToDeg;

const Rigid3d kMotion =
    MotionFromCenter(Eigen::Vector3d(1.0, 0.1, 0.2), 8.0, Eigen::Vector3d(0.2, 1.0, 0.1));
const Eigen::Vector3d kPlaneNormal = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
constexpr double kPlaneDistance = -6.0;  // normal . p = distance, in front of camera 1

std::vector<int> AllIndices(size_t n) {
  std::vector<int> indices(n);
  std::iota(indices.begin(), indices.end(), 0);
  return indices;
}

// Matrices equal up to a non-zero scale (including sign).
double ProjectiveDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d an = a / a.norm(), bn = b / b.norm();
  return std::min((an - bn).norm(), (an + bn).norm());
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// H21 = K (R + t n^T / d) K^-1 for the plane n . X1 = d.
Eigen::Matrix3d TrueHomography(const Camera& camera) {
  const Eigen::Matrix3d k = camera.K();
  return k *
         (kMotion.RotationMatrix() +
          kMotion.translation * kPlaneNormal.transpose() / kPlaneDistance) *
         k.inverse();
}

// True hypothesis among `hypotheses`: rotation and translation direction errors.
bool ContainsMotion(const std::vector<Rigid3d>& hypotheses, const Rigid3d& truth,
                    double tol_deg) {
  for (const Rigid3d& h : hypotheses) {
    if (RadToDeg(h.rotation.angularDistance(truth.rotation)) < tol_deg &&
        AngleDeg(h.translation, truth.translation) < tol_deg) {
      return true;
    }
  }
  return false;
}

TEST(EstimateHomography, FourExactPairsGiveTrueHomography) {
  Rng rng(1);
  const auto scene =
      testing::MakePlaneScene(kMotion, 4, kPlaneNormal, kPlaneDistance, &rng);
  const auto h = EstimateHomography(scene.pixels1, scene.pixels2, AllIndices(4));
  ASSERT_TRUE(h.has_value());
  EXPECT_LT(ProjectiveDistance(*h, TrueHomography(scene.camera)), 1e-9);
}

TEST(EstimateHomography, RefusesThreeCollinearPoints) {
  const std::vector<Eigen::Vector2d> p1 = {{10, 10}, {20, 20}, {30, 30}, {50, 200}};
  const std::vector<Eigen::Vector2d> p2 = {{12, 11}, {22, 21}, {32, 31}, {40, 190}};
  EXPECT_FALSE(EstimateHomography(p1, p2, AllIndices(4)).has_value());
}

TEST(EstimateFundamental, EightExactPairsGiveTrueRankTwoMatrix) {
  Rng rng(2);
  const auto scene = testing::MakeCloudScene(kMotion, 8, &rng);
  const auto f = EstimateFundamental(scene.pixels1, scene.pixels2, AllIndices(8));
  ASSERT_TRUE(f.has_value());
  const Eigen::Matrix3d k_inv = scene.camera.K().inverse();
  const Eigen::Matrix3d f_true =
      k_inv.transpose() * Skew(kMotion.translation) * kMotion.RotationMatrix() * k_inv;
  EXPECT_LT(ProjectiveDistance(*f, f_true), 1e-7);
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(*f).singularValues();
  EXPECT_LT(sv(2), 1e-12 * sv(0));
}

TEST(EstimateFundamental, RefusesPlanarPoints) {
  // All pairs on one plane: F is a 3-parameter family ([e]x H for any e).
  Rng rng(3);
  const auto scene =
      testing::MakePlaneScene(kMotion, 12, kPlaneNormal, kPlaneDistance, &rng);
  EXPECT_FALSE(
      EstimateFundamental(scene.pixels1, scene.pixels2, AllIndices(12)).has_value());
}

TEST(ScoreModels, ExactModelsScoreEveryPairFully) {
  Rng rng(4);
  const auto plane =
      testing::MakePlaneScene(kMotion, 50, kPlaneNormal, kPlaneDistance, &rng);
  const ModelScore h =
      ScoreHomography(TrueHomography(plane.camera), plane.pixels1, plane.pixels2, 1.0);
  EXPECT_EQ(h.num_inliers, 50);
  EXPECT_NEAR(h.score, 50 * 2 * kChi2TwoDof95, 1e-6);

  auto cloud = testing::MakeCloudScene(kMotion, 50, &rng);
  const Eigen::Matrix3d k_inv = cloud.camera.K().inverse();
  const Eigen::Matrix3d f_true =
      k_inv.transpose() * Skew(kMotion.translation) * kMotion.RotationMatrix() * k_inv;
  // Shift one point 3 px off its epipolar line in image 2: 9 > 3.841 there,
  // so it stops being an inlier and loses at least that image's score.
  const Eigen::Vector3d line2 = f_true * cloud.pixels1[0].homogeneous();
  cloud.pixels2[0] += 3.0 * line2.head<2>().normalized();
  const ModelScore f = ScoreFundamental(f_true, cloud.pixels1, cloud.pixels2, 1.0);
  EXPECT_EQ(f.num_inliers, 49);
  EXPECT_FALSE(f.inlier[0]);
  EXPECT_GT(f.score, 98 * kChi2TwoDof95 - 1e-6);
  EXPECT_LT(f.score, 99 * kChi2TwoDof95 + 1e-6);
}

TEST(DecomposeHomography, EightHypothesesContainTrueMotion) {
  const Camera camera;
  const std::vector<Rigid3d> hypotheses =
      DecomposeHomography(TrueHomography(camera), camera.K());
  ASSERT_EQ(hypotheses.size(), 8u);
  EXPECT_TRUE(ContainsMotion(hypotheses, kMotion, 1e-6));
  for (const Rigid3d& h : hypotheses) EXPECT_NEAR(h.translation.norm(), 1.0, 1e-12);
}

TEST(DecomposeHomography, RefusesPureRotation) {
  const Camera camera;
  const Eigen::Matrix3d k = camera.K();
  const Eigen::Matrix3d h = k * kMotion.RotationMatrix() * k.inverse();
  EXPECT_TRUE(DecomposeHomography(2.5 * h, k).empty());
}

TEST(DecomposeEssential, FourHypothesesContainTrueMotion) {
  const Eigen::Matrix3d e = Skew(kMotion.translation) * kMotion.RotationMatrix();
  for (double sign : {1.0, -1.0}) {
    const std::vector<Rigid3d> hypotheses = DecomposeEssential(sign * e);
    ASSERT_EQ(hypotheses.size(), 4u);
    EXPECT_TRUE(ContainsMotion(hypotheses, kMotion, 1e-6));
  }
}

TEST(SampsonErrorPx, ZeroOnEpipolarLineAndBoundedByLineDistance) {
  Rng rng(5);
  const auto scene = testing::MakeCloudScene(kMotion, 20, &rng);
  const Eigen::Matrix3d f = FundamentalFromMotion(kMotion, scene.camera.K());
  for (size_t i = 0; i < scene.pixels1.size(); ++i) {
    EXPECT_NEAR(SampsonErrorPx(f, scene.pixels1[i], scene.pixels2[i]), 0.0, 1e-9);
    // x2 moved 1 px off its line: the correction is shared with x1, so the
    // first-order geometric error lies in (0, 1] px, its sign follows the side.
    const Eigen::Vector2d normal2 =
        (f * scene.pixels1[i].homogeneous()).head<2>().normalized();
    const double plus = SampsonErrorPx(f, scene.pixels1[i], scene.pixels2[i] + normal2);
    const double minus = SampsonErrorPx(f, scene.pixels1[i], scene.pixels2[i] - normal2);
    EXPECT_GT(plus, 0.3);
    EXPECT_LE(plus, 1.0 + 1e-9);
    EXPECT_NEAR(minus, -plus, 1e-3);
  }
}

TEST(RefineRelativePose, ConvergesToTrueMotionFromPerturbedStart) {
  Rng rng(6);
  const auto scene = testing::MakeCloudScene(kMotion, 100, &rng);
  const Rigid3d truth(kMotion.rotation, kMotion.translation.normalized());
  const Rigid3d start(
      Eigen::Quaterniond(
          Eigen::AngleAxisd(testing::DegToRad(2.0), Eigen::Vector3d::UnitX())) *
          truth.rotation,
      (truth.translation + Eigen::Vector3d(0.0, 0.15, -0.1)).normalized());
  ASSERT_GT(AngleDeg(start.translation, truth.translation), 8.0);
  const Rigid3d refined =
      RefineRelativePose(start, scene.camera.K(), scene.pixels1, scene.pixels2,
                         AllIndices(scene.pixels1.size()), 1.0);
  EXPECT_LT(RadToDeg(refined.rotation.angularDistance(truth.rotation)), 1e-5);
  EXPECT_LT(AngleDeg(refined.translation, truth.translation), 1e-5);
  EXPECT_NEAR(refined.translation.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace ptisim::slam
