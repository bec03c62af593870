#include "slam/semantic/direct_depth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

// An infinite plane n . X = offset carrying a seeded random lattice texture,
// bilinearly interpolated between lattice nodes `texel` apart.
struct TexturedPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, world
  double offset = 4.0;                                // world units
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  // in-plane texture axes
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();
  double texel = 0.03;  // lattice spacing, world units
  uint64_t seed = 11;
  bool flat = false;  // constant grey instead of the texture
};

// Grey level of lattice node (i, j), seeded.
double Lattice(const TexturedPlane& plane, int64_t i, int64_t j) {
  const uint64_t key = (uint64_t(i) << 32) ^ (uint64_t(j) & 0xffffffffULL);
  return 20.0 + 215.0 * HashToUnit(HashCombine(plane.seed, key));
}

// Bilinear interpolation of the lattice at texture coordinates (a, b), in texels.
double Texture(const TexturedPlane& plane, double a, double b) {
  if (plane.flat) return 128.0;
  const int64_t i = int64_t(std::floor(a)), j = int64_t(std::floor(b));
  const double fa = a - i, fb = b - j;
  return (1 - fa) * (1 - fb) * Lattice(plane, i, j) +
         fa * (1 - fb) * Lattice(plane, i + 1, j) +
         (1 - fa) * fb * Lattice(plane, i, j + 1) +
         fa * fb * Lattice(plane, i + 1, j + 1);
}

// Depth z (camera frame) of the plane seen through `pixel`: exact ray-plane hit.
double TrueDepth(const Camera& camera, const Rigid3d& cam_from_world,
                 const TexturedPlane& plane, const Eigen::Vector2d& pixel) {
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  return (plane.offset - plane.normal.dot(world_from_cam.translation)) /
         plane.normal.dot(world_from_cam.rotation * camera.CamFromImg(pixel));
}

// The exact image of the plane: per pixel a ray-plane hit and a texture sample.
// In camera coordinates the hit of ray r = (x, y, 1) is z r with z = c / (n . r),
// and its texture coordinates are affine in z r.
cv::Mat Render(const Camera& camera, const Rigid3d& cam_from_world,
               const TexturedPlane& plane) {
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  const Eigen::Matrix3d cam_from_world_rotation = cam_from_world.RotationMatrix();
  const Eigen::Vector3d& centre = world_from_cam.translation;
  const Eigen::Vector3d n = cam_from_world_rotation * plane.normal;
  const Eigen::Vector3d u = cam_from_world_rotation * plane.axis_u / plane.texel;
  const Eigen::Vector3d v = cam_from_world_rotation * plane.axis_v / plane.texel;
  const double c = plane.offset - plane.normal.dot(centre);
  const double a0 = centre.dot(plane.axis_u) / plane.texel;
  const double b0 = centre.dot(plane.axis_v) / plane.texel;
  cv::Mat image(camera.height, camera.width, CV_8UC1);
  for (int y = 0; y < camera.height; ++y) {
    const double ry = (y - camera.cy) / camera.fy;
    uint8_t* row = image.ptr<uint8_t>(y);
    for (int x = 0; x < camera.width; ++x) {
      const double rx = (x - camera.cx) / camera.fx;
      const double z = c / (n.x() * rx + n.y() * ry + n.z());
      const double a = a0 + z * (u.x() * rx + u.y() * ry + u.z());
      const double b = b0 + z * (v.x() * rx + v.y() * ry + v.z());
      row[x] = cv::saturate_cast<uint8_t>(Texture(plane, a, b));
    }
  }
  return image;
}

// A reference keyframe and `count` later ones translated by k x baseline along
// a mostly sideways direction, all looking at the point `depth` ahead of the
// reference (as a UAV keeps its target in view) with small seeded rotations.
std::vector<Rigid3d> BatchPoses(int count, double baseline, double depth, uint64_t seed) {
  Rng rng(seed);
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, 0.35, 0.08).normalized();
  const Eigen::Vector3d target(0.0, 0.0, depth);
  std::vector<Rigid3d> cam_from_world;
  for (int k = 0; k <= count; ++k) {
    const Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    const Eigen::Quaterniond jitter(
        Eigen::AngleAxisd(rng.Uniform(0.0, 1.0) * M_PI / 180.0, axis.normalized()));
    const Rigid3d look =
        LookAt(k * baseline * direction, target, -Eigen::Vector3d::UnitY());
    cam_from_world.push_back(Rigid3d(look.rotation * jitter, look.translation).Inverse());
  }
  return cam_from_world;
}

struct Scene {
  Camera camera;
  DepthView reference;
  std::vector<DepthView> later;
  TexturedPlane plane;
};

// The scene of a plane at about `depth` and its batch, everything scaled by `scale`.
Scene MakeScene(const Camera& camera, TexturedPlane plane, double depth, double scale,
                int later_count = 9) {
  plane.offset *= scale;
  plane.texel *= scale;
  std::vector<Rigid3d> poses =
      BatchPoses(later_count, 0.06 * depth * scale, depth * scale, 5);
  Scene scene;
  scene.camera = camera;
  scene.plane = plane;
  scene.reference = {Render(camera, poses[0], plane), poses[0]};
  for (int k = 1; k <= later_count; ++k) {
    scene.later.push_back({Render(camera, poses[k], plane), poses[k]});
  }
  return scene;
}

Camera SmallCamera() {
  Camera camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = camera.fy = 500.0;
  camera.cx = 159.5;
  camera.cy = 119.5;
  return camera;
}

TexturedPlane FrontoParallel() { return TexturedPlane(); }

TexturedPlane Slanted() {
  TexturedPlane plane;
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(35.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(-15.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  plane.normal = tilt.col(2);
  plane.axis_u = tilt.col(0);
  plane.axis_v = tilt.col(1);
  plane.offset = plane.normal.dot(Eigen::Vector3d(0.0, 0.0, 4.0));
  plane.texel = 0.045;  // about 3 px where the plane recedes most
  return plane;
}

// A centred rectangular RoI covering `fraction` of each image side.
cv::Mat CentreMask(const Camera& camera, double fraction = 0.4) {
  cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  const int w = int(camera.width * fraction), h = int(camera.height * fraction);
  mask(cv::Rect((camera.width - w) / 2, (camera.height - h) / 2, w, h)).setTo(255);
  return mask;
}

// Rendered once, shared by the tests (rendering dominates their run time).
const Scene& FrontoScene() {
  static const Scene scene = MakeScene(SmallCamera(), FrontoParallel(), 4.0, 1.0);
  return scene;
}
const Scene& SlantedScene() {
  static const Scene scene = MakeScene(SmallCamera(), Slanted(), 4.0, 1.0);
  return scene;
}

// Relative depth errors |z - z_true| / z_true of the estimates, sorted.
std::vector<double> RelativeErrors(const Scene& scene,
                                   const std::vector<DepthPixel>& pixels) {
  std::vector<double> errors;
  for (const DepthPixel& p : pixels) {
    const double truth = TrueDepth(scene.camera, scene.reference.cam_from_world,
                                   scene.plane, p.pixel.cast<double>());
    errors.push_back(std::abs(1.0 / p.inverse_depth - truth) / truth);
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

double Quantile(const std::vector<double>& sorted, double q) {
  return sorted[size_t(q * (sorted.size() - 1))];
}

// Fraction of estimates more than 2 % off: wrong matches, which Sec. 3.2.2
// expects ("outliers typically come from estimation errors") and filters.
double OutlierFraction(const std::vector<double>& errors) {
  return double(std::count_if(errors.begin(), errors.end(),
                              [](double e) { return e > 0.02; })) /
         errors.size();
}

TEST(Zncc, IdenticalBlocksScoreOne) {
  Rng rng(3);
  cv::Mat a(20, 20, CV_8UC1);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) a.at<uint8_t>(y, x) = uint8_t(rng.UniformInt(0, 120));
  EXPECT_NEAR(Zncc(a, {10, 10}, a, {10, 10}, 5), 1.0, 1e-12);
  // A different block of the same random image correlates much less.
  EXPECT_LT(Zncc(a, {10, 10}, a, {4, 13}, 5), 0.8);
}

TEST(Zncc, InvariantToAffineBrightness) {
  Rng rng(4);
  cv::Mat a(20, 20, CV_8UC1), b(20, 20, CV_8UC1), inverted(20, 20, CV_8UC1);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      const int v = int(rng.UniformInt(0, 120));
      a.at<uint8_t>(y, x) = uint8_t(v);
      b.at<uint8_t>(y + 0, x) = uint8_t(2 * v + 10);  // exact in 8 bits
      inverted.at<uint8_t>(y, x) = uint8_t(255 - v);
    }
  }
  EXPECT_NEAR(Zncc(a, {9, 9}, b, {9, 9}, 7), 1.0, 1e-12);
  EXPECT_NEAR(Zncc(a, {9, 9}, inverted, {9, 9}, 7), -1.0, 1e-12);
}

TEST(Zncc, FlatOrOutsideIsNan) {
  cv::Mat flat(20, 20, CV_8UC1, cv::Scalar(77));
  cv::Mat textured(20, 20, CV_8UC1);
  cv::randu(textured, 0, 255);
  EXPECT_TRUE(std::isnan(Zncc(flat, {10, 10}, textured, {10, 10}, 5)));
  EXPECT_TRUE(std::isnan(Zncc(textured, {10, 10}, flat, {10, 10}, 5)));
  EXPECT_TRUE(std::isnan(Zncc(textured, {1, 10}, textured, {10, 10}, 5)));
  EXPECT_TRUE(std::isnan(Zncc(textured, {10, 10}, textured, {10, 18}, 5)));
  EXPECT_FALSE(std::isnan(Zncc(textured, {2, 2}, textured, {17, 17}, 5)));
}

TEST(FuseInverseDepth, MatchesTheClosedFormOfEq7) {
  const InverseDepthGaussian fused = FuseInverseDepth({0.5, 0.04}, {0.3, 0.01});
  EXPECT_NEAR(fused.mean, (0.01 * 0.5 + 0.04 * 0.3) / 0.05, 1e-15);  // 0.34
  EXPECT_NEAR(fused.variance, 0.04 * 0.01 / 0.05, 1e-15);            // 0.008
  // Symmetric, and precisions add up.
  const InverseDepthGaussian swapped = FuseInverseDepth({0.3, 0.01}, {0.5, 0.04});
  EXPECT_NEAR(swapped.mean, fused.mean, 1e-15);
  EXPECT_NEAR(1.0 / fused.variance, 1.0 / 0.04 + 1.0 / 0.01, 1e-9);
}

TEST(DisparityInverseRangeSigma, EqualsTheEffectOfAOnePixelMatchError) {
  // Reference at the origin, current camera 0.3 to the right (same rotation),
  // point at 4 on the optical axis; f = 500 px. A match one pixel off in the
  // current image triangulates to z' = f b / (disparity - 1).
  const double f = 500.0, b = 0.3, z = 4.0;
  const double disparity = f * b / z;
  const double z_plus = f * b / (disparity - 1.0);
  const double sigma =
      DisparityInverseRangeSigma(Eigen::Vector3d::UnitZ(), z, Eigen::Vector3d(b, 0, 0),
                                 2.0 * std::atan(1.0 / (2.0 * f)));
  // The current image sees the point 37.5 px off centre, where a pixel subtends
  // cos^2(4.3 deg) = 0.994 of the central pixel angle eq. 8 uses.
  EXPECT_NEAR(sigma, 1.0 / z - 1.0 / z_plus, 0.007 * sigma);
  EXPECT_NEAR(sigma, 1.0 / (f * b), 0.05 / (f * b));  // the stereo rule of thumb
}

TEST(EstimateDepths, RecoversAFrontoParallelPlane) {
  const Scene& scene = FrontoScene();
  DirectDepthStats stats;
  // scene_depth is the map's median depth, not the plane's exact depth.
  const DirectDepthOptions options;
  const std::vector<DepthPixel> pixels =
      EstimateDepths(scene.camera, scene.reference, scene.later, CentreMask(scene.camera),
                     /*scene_depth=*/4.5, options, &stats);
  ASSERT_FALSE(pixels.empty());
  const std::vector<double> errors = RelativeErrors(scene, pixels);
  std::printf(
      "fronto: selected %d searched %d matches %d kept %d; rel. error median %.5f "
      "p99 %.5f max %.5f, > 2 %%: %.5f\n",
      stats.selected, stats.searched, stats.matches, stats.kept, Quantile(errors, 0.5),
      Quantile(errors, 0.99), errors.back(), OutlierFraction(errors));
  EXPECT_GT(stats.selected, 10000);
  EXPECT_GT(stats.kept, stats.selected * 3 / 4);
  EXPECT_EQ(stats.kept, int(pixels.size()));
  EXPECT_LT(Quantile(errors, 0.5), 0.0015);
  EXPECT_LT(Quantile(errors, 0.99), 0.006);
  EXPECT_LT(OutlierFraction(errors), 0.001);
  for (const DepthPixel& p : pixels) {
    EXPECT_GE(p.observations, 2);
    EXPECT_LE(p.sigma, options.final_sigma_x_depth / 4.5);
    EXPECT_NEAR(p.point_ref.z(), 1.0 / p.inverse_depth, 1e-12);
    const Eigen::Vector2d back(
        scene.camera.fx * p.point_ref.x() / p.point_ref.z() + scene.camera.cx,
        scene.camera.fy * p.point_ref.y() / p.point_ref.z() + scene.camera.cy);
    EXPECT_NEAR((back - p.pixel.cast<double>()).norm(), 0.0, 1e-9);
  }
}

// The final sigma threshold of the std reading of Section 4.1 (0.001 /m at
// 3 m); the default, 0.0105, keeps more pixels (FinalSigmaTradesPointsForAccuracy).
DirectDepthOptions StrictOptions() {
  DirectDepthOptions options;
  options.final_sigma_x_depth = 0.003;
  return options;
}

TEST(EstimateDepths, RecoversASlantedPlane) {
  const Scene& scene = SlantedScene();
  DirectDepthStats stats;
  const std::vector<DepthPixel> pixels =
      EstimateDepths(scene.camera, scene.reference, scene.later, CentreMask(scene.camera),
                     /*scene_depth=*/4.0, StrictOptions(), &stats);
  ASSERT_FALSE(pixels.empty());
  const std::vector<double> errors = RelativeErrors(scene, pixels);
  double z_min = 1e9, z_max = 0.0;
  for (const DepthPixel& p : pixels) {
    z_min = std::min(z_min, p.point_ref.z());
    z_max = std::max(z_max, p.point_ref.z());
  }
  std::printf(
      "slanted: selected %d searched %d matches %d kept %d; depth %.2f..%.2f; rel. "
      "error median %.5f p99 %.5f max %.5f, > 2 %%: %.5f\n",
      stats.selected, stats.searched, stats.matches, stats.kept, z_min, z_max,
      Quantile(errors, 0.5), Quantile(errors, 0.99), errors.back(),
      OutlierFraction(errors));
  EXPECT_GT(stats.kept, stats.selected / 3);
  EXPECT_GT(z_max - z_min, 1.0);  // the plane really is slanted
  EXPECT_LT(Quantile(errors, 0.5), 0.002);
  EXPECT_LT(Quantile(errors, 0.99), 0.01);
  EXPECT_LT(OutlierFraction(errors), 0.002);
}

TEST(EstimateDepths, FinalSigmaTradesPointsForAccuracy) {
  // Along the slanted plane the far pixels see less parallax: a looser final
  // sigma keeps more of them, and with them more large errors; every kept
  // pixel still meets its own threshold.
  const Scene& scene = SlantedScene();
  const DirectDepthOptions strict = StrictOptions(), loose;
  ASSERT_GT(loose.final_sigma_x_depth, strict.final_sigma_x_depth);
  DirectDepthStats strict_stats, loose_stats;
  const std::vector<DepthPixel> a =
      EstimateDepths(scene.camera, scene.reference, scene.later, CentreMask(scene.camera),
                     4.0, strict, &strict_stats);
  const std::vector<DepthPixel> b =
      EstimateDepths(scene.camera, scene.reference, scene.later, CentreMask(scene.camera),
                     4.0, loose, &loose_stats);
  EXPECT_EQ(strict_stats.selected, loose_stats.selected);
  EXPECT_GT(b.size(), a.size());
  for (const DepthPixel& p : b) EXPECT_LE(p.sigma, loose.final_sigma_x_depth / 4.0);
  const std::vector<double> strict_errors = RelativeErrors(scene, a);
  const std::vector<double> loose_errors = RelativeErrors(scene, b);
  std::printf("slanted: strict kept %zu, > 2 %% %.5f; default kept %zu, > 2 %% %.5f\n",
              a.size(), OutlierFraction(strict_errors), b.size(),
              OutlierFraction(loose_errors));
  EXPECT_GE(OutlierFraction(loose_errors), OutlierFraction(strict_errors));
  // Still a depth map: the median error stays as small as the strict one's bound.
  EXPECT_LT(Quantile(loose_errors, 0.5), 0.002);
}

TEST(EstimateDepths, OnlyMaskedPixelsAreEstimated) {
  const Scene& scene = FrontoScene();
  cv::Mat mask(scene.camera.height, scene.camera.width, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {160, 120}, 30, cv::Scalar(255), cv::FILLED);
  const std::vector<DepthPixel> pixels = EstimateDepths(
      scene.camera, scene.reference, scene.later, mask, 4.0, DirectDepthOptions());
  EXPECT_GT(pixels.size(), 2000u);
  for (const DepthPixel& p : pixels) {
    EXPECT_NE(mask.at<uint8_t>(p.pixel.y(), p.pixel.x()), 0) << p.pixel.transpose();
  }
  // An empty mask estimates nothing.
  DirectDepthStats stats;
  EXPECT_TRUE(EstimateDepths(scene.camera, scene.reference, scene.later,
                             cv::Mat::zeros(mask.size(), CV_8UC1), 4.0,
                             DirectDepthOptions(), &stats)
                  .empty());
  EXPECT_EQ(stats.selected, 0);
}

TEST(EstimateDepths, FlatTextureGivesNothing) {
  TexturedPlane plane = FrontoParallel();
  plane.flat = true;
  const Scene scene = MakeScene(SmallCamera(), plane, 4.0, 1.0, 2);
  DirectDepthStats stats;
  EXPECT_TRUE(EstimateDepths(scene.camera, scene.reference, scene.later,
                             CentreMask(scene.camera, 1.0), 4.0, DirectDepthOptions(),
                             &stats)
                  .empty());
  EXPECT_EQ(stats.selected, 0);
  EXPECT_EQ(stats.searched, 0);
}

TEST(EstimateDepths, ScalingTheSceneScalesTheDepths) {
  const Scene& unit = SlantedScene();
  const Scene scaled = MakeScene(SmallCamera(), Slanted(), 4.0, 7.0);
  const cv::Mat mask = CentreMask(unit.camera, 0.3);
  const std::vector<DepthPixel> a =
      EstimateDepths(unit.camera, unit.reference, unit.later, mask, 4.0, {});
  const std::vector<DepthPixel> b =
      EstimateDepths(scaled.camera, scaled.reference, scaled.later, mask, 28.0, {});
  ASSERT_GT(a.size(), 1000u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].pixel, b[i].pixel);
    EXPECT_NEAR(b[i].point_ref.z() / a[i].point_ref.z(), 7.0, 7e-6);
    EXPECT_NEAR(b[i].sigma * 7.0 / a[i].sigma, 1.0, 1e-6);
    EXPECT_EQ(a[i].observations, b[i].observations);
  }
}

TEST(EstimateDepths, OneLaterViewIsNotEnoughWithTheDefaults) {
  // A single match never meets min_observations = 2; with 1 allowed, a single
  // short baseline still leaves sigma above the paper's final threshold.
  const Scene& full = FrontoScene();
  const std::vector<DepthView> first(full.later.begin(), full.later.begin() + 1);
  const cv::Mat mask = CentreMask(full.camera, 0.25);
  DirectDepthStats stats;
  EXPECT_TRUE(EstimateDepths(full.camera, full.reference, first, mask, 4.0,
                             DirectDepthOptions(), &stats)
                  .empty());
  EXPECT_GT(stats.matches, stats.selected * 9 / 10);
  DirectDepthOptions one;
  one.min_observations = 1;
  EXPECT_TRUE(EstimateDepths(full.camera, full.reference, first, mask, 4.0, one).empty());
  // Loosening the final threshold keeps them, and their depth is near 4.
  one.final_sigma_x_depth = 0.1;
  const std::vector<DepthPixel> loose =
      EstimateDepths(full.camera, full.reference, first, mask, 4.0, one);
  EXPECT_GT(loose.size(), size_t(stats.selected * 9 / 10));
  const std::vector<double> errors = RelativeErrors(full, loose);
  EXPECT_LT(Quantile(errors, 0.5), 0.02);
}

TEST(EstimateDepths, TimingAt640x480WithTenKeyframes) {
  Camera camera;  // 640 x 480, f = 500 px
  const Scene scene = MakeScene(camera, Slanted(), 4.0, 1.0, 9);
  // Three tall insulator-like RoIs.
  cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  for (const int x : {200, 300, 400}) {
    cv::rectangle(mask, cv::Rect(x, 160, 24, 60), cv::Scalar(255), cv::FILLED);
  }
  DirectDepthStats stats;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<DepthPixel> pixels = EstimateDepths(
      camera, scene.reference, scene.later, mask, 4.0, DirectDepthOptions(), &stats);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
          .count();
  std::printf("640x480, N = 10: selected %d searched %d matches %d kept %d in %.1f ms\n",
              stats.selected, stats.searched, stats.matches, stats.kept, ms);
  EXPECT_GT(stats.selected, 2500);
  EXPECT_LT(stats.selected, 4500);
  EXPECT_GT(stats.kept, stats.selected / 3);
}

}  // namespace
}  // namespace ptisim::slam
