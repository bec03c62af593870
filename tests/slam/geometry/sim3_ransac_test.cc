#include "slam/geometry/sim3_ransac.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/slam/geometry/synthetic_two_view.h"

namespace ptisim::slam {
namespace {

using testing::RadToDeg;

// A random point in front of the camera, inside the image, at depth [3, 8].
Eigen::Vector3d RandomVisiblePoint(const Camera& camera, Rng* rng) {
  return rng->Uniform(3.0, 8.0) * testing::RandomRay(camera, rng);
}

// Matches of `num` points seen by both keyframes related by `s12`; a
// `outlier_fraction` of them pair keyframe 1's point with an unrelated point
// of keyframe 2. Map points carry 0.2 % depth noise, pixels 0.5 px noise,
// keypoints come from octaves 0..3 (scale factor 1.2).
struct Sim3Scene {
  std::vector<Sim3Match> matches;
  std::vector<bool> outlier;
};

Sim3Scene MakeSim3Scene(const Camera& camera, const Sim3d& s12, int num,
                        double outlier_fraction, Rng* rng) {
  Sim3Scene scene;
  auto noisy = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(
        p +
        0.002 * p.norm() * Eigen::Vector3d(rng->Normal(), rng->Normal(), rng->Normal()));
  };
  auto observe = [&](const Eigen::Vector3d& p, double sigma2) {
    const double sigma = std::sqrt(sigma2) * 0.5;
    return Eigen::Vector2d(ProjectPinhole(camera, p) +
                           Eigen::Vector2d(rng->Normal(0, sigma), rng->Normal(0, sigma)));
  };
  while (static_cast<int>(scene.matches.size()) < num) {
    const Eigen::Vector3d p2 = RandomVisiblePoint(camera, rng);
    const Eigen::Vector3d p1 = s12 * p2;
    if (p1.z() < 0.5 || !camera.InImage(ProjectPinhole(camera, p1))) continue;
    Sim3Match m;
    m.sigma2_1_px2 = std::pow(1.2, 2 * rng->UniformInt(0, 3));
    m.sigma2_2_px2 = std::pow(1.2, 2 * rng->UniformInt(0, 3));
    const bool outlier = rng->Uniform() < outlier_fraction;
    const Eigen::Vector3d q2 = outlier ? RandomVisiblePoint(camera, rng) : p2;
    m.point1_cam1 = noisy(p1);
    m.point2_cam2 = noisy(q2);
    m.pixel1 = observe(p1, m.sigma2_1_px2);
    m.pixel2 = observe(q2, m.sigma2_2_px2);
    scene.matches.push_back(m);
    scene.outlier.push_back(outlier);
  }
  return scene;
}

Sim3d MakeSim3(double scale) {
  // Keyframe 2 half a unit to the side of keyframe 1 (in keyframe-1 units),
  // turned 12 degrees; points of keyframe 2 are scaled by `scale` into 1.
  const Eigen::Quaterniond r(Eigen::AngleAxisd(
      testing::DegToRad(12.0), Eigen::Vector3d(0.1, 1.0, -0.2).normalized()));
  return Sim3d(scale, r, Eigen::Vector3d(-0.5, 0.1, 0.3));
}

TEST(EstimateSim3Ransac, RecoversKnownSim3WithThirtyPercentOutliers) {
  const Camera camera;
  for (double scale : {0.5, 1.7, 3.0}) {
    Rng rng(21);
    const Sim3d truth = MakeSim3(scale);
    const Sim3Scene scene = MakeSim3Scene(camera, truth, 150, 0.3, &rng);
    Sim3RansacOptions options;
    options.seed = 5;
    const auto result = EstimateSim3Ransac(options, camera, scene.matches);
    ASSERT_TRUE(result.has_value()) << "scale " << scale;
    const Sim3d& s = result->cam1_from_cam2;
    int outliers = 0, outliers_flagged = 0, inliers = 0, inliers_kept = 0;
    for (size_t i = 0; i < scene.outlier.size(); ++i) {
      if (scene.outlier[i]) {
        ++outliers;
        outliers_flagged += !result->inlier[i];
      } else {
        ++inliers;
        inliers_kept += result->inlier[i];
      }
    }
    const double rotation_deg = RadToDeg(s.rotation.angularDistance(truth.rotation));
    std::printf(
        "scale %.1f: estimated %.4f, rotation %.4f deg, translation error %.4f, "
        "outliers flagged %d/%d, inliers kept %d/%d\n",
        scale, s.scale, rotation_deg, (s.translation - truth.translation).norm(),
        outliers_flagged, outliers, inliers_kept, inliers);
    // Margins from 300 runs (100 seeds x 3 scales): scale within 1 %,
    // rotation < 0.32 deg, at most one random outlier consistent by chance,
    // >= 89 % of inliers kept.
    EXPECT_NEAR(s.scale / scale, 1.0, 0.01);
    EXPECT_LT(rotation_deg, 0.5);
    EXPECT_LT((s.translation - truth.translation).norm(), 0.02 * scale + 0.02);
    EXPECT_GE(outliers_flagged, outliers - 1);
    EXPECT_GE(inliers_kept, 0.85 * inliers);
    EXPECT_EQ(result->num_inliers, inliers_kept + (outliers - outliers_flagged));
  }
}

TEST(Sim3RansacOptions, CheckRejectsOutOfRangeFields) {
  EXPECT_TRUE(Sim3RansacOptions().Check());
  Sim3RansacOptions bad;
  bad.min_inliers = 2;  // below the 3-point minimal set
  EXPECT_FALSE(bad.Check());
  bad = Sim3RansacOptions();
  bad.probability = 1.0;
  EXPECT_FALSE(bad.Check());
}

TEST(EstimateSim3Ransac, RefusesPureNoise) {
  const Camera camera;
  Rng rng(22);
  const Sim3Scene scene = MakeSim3Scene(camera, MakeSim3(1.0), 150, 1.0, &rng);
  Sim3RansacOptions options;
  options.seed = 5;
  EXPECT_FALSE(EstimateSim3Ransac(options, camera, scene.matches).has_value());
}

TEST(EstimateSim3Ransac, RefusesTooFewMatches) {
  const Camera camera;
  Rng rng(23);
  const Sim3Scene scene = MakeSim3Scene(camera, MakeSim3(2.0), 15, 0.0, &rng);
  Sim3RansacOptions options;
  EXPECT_FALSE(EstimateSim3Ransac(options, camera, scene.matches).has_value());
  options.min_inliers = 10;
  EXPECT_TRUE(EstimateSim3Ransac(options, camera, scene.matches).has_value());
}

TEST(EstimateSim3Ransac, SameSeedSameResult) {
  const Camera camera;
  Rng rng(24);
  const Sim3Scene scene = MakeSim3Scene(camera, MakeSim3(2.0), 100, 0.3, &rng);
  Sim3RansacOptions options;
  options.seed = 9;
  const auto a = EstimateSim3Ransac(options, camera, scene.matches);
  const auto b = EstimateSim3Ransac(options, camera, scene.matches);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->cam1_from_cam2.scale, b->cam1_from_cam2.scale);
  EXPECT_EQ(a->cam1_from_cam2.rotation.coeffs(), b->cam1_from_cam2.rotation.coeffs());
  EXPECT_EQ(a->cam1_from_cam2.translation, b->cam1_from_cam2.translation);
  EXPECT_EQ(a->inlier, b->inlier);
}

}  // namespace
}  // namespace ptisim::slam
