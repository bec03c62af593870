// The synthetic renderer against closed-form truth: depth of a plane seen
// face-on, the silhouette of a cube, seeded textures with contrast.

#include "tests/slam/testing/textured_world.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace ptisim::slam::synthetic {
namespace {

// Coarse textures: these tests look at geometry, and a 20 m plane at the
// default 100 texels/m takes half a second to texture.
TexturedWorld::Options CoarseTextures() {
  TexturedWorld::Options options;
  options.texture.texels_per_m = 20.0;
  return options;
}

TEST(TexturedWorld, FaceOnPlaneHasConstantDepth) {
  TexturedWorld world(CoarseTextures());
  world.AddQuad({-10, 3, -10}, {20, 0, 0}, {0, 0, 20});  // the plane y = 3
  const Rigid3d world_from_cam = LookAt(Eigen::Vector3d::Zero(), {0, 1, 0});
  const cv::Mat depth = world.RenderDepth(SmallCamera(), world_from_cam);
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_NEAR(lo, 3.0, 1e-9);
  EXPECT_NEAR(hi, 3.0, 1e-9);
}

TEST(TexturedWorld, CubeMaskIsItsFrontFaceSilhouette) {
  TexturedWorld world(CoarseTextures());
  world.AddQuad({-10, 6, -10}, {20, 0, 0}, {0, 0, 20});  // background wall
  world.AddBox({0, 0, 0}, {1, 1, 1}, 3);
  // Front face at 2.5 m: half edge 0.5 m -> 260 * 0.5 / 2.5 = 52 px; the side
  // faces lie inside that silhouette.
  const Camera camera = SmallCamera();
  const cv::Mat mask = world.RenderMask(camera, LookAt({0, -3, 0}, {0, 0, 0}), 3);
  const cv::Rect box = cv::boundingRect(mask);
  EXPECT_NEAR(box.x, camera.cx - 52, 1.0);
  EXPECT_NEAR(box.y, camera.cy - 52, 1.0);
  EXPECT_NEAR(box.width, 104, 1.0);
  EXPECT_NEAR(box.height, 104, 1.0);
  EXPECT_NEAR(cv::countNonZero(mask), 104 * 104, 2 * 104);
  EXPECT_EQ(cv::countNonZero(world.RenderMask(camera, LookAt({0, -3, 0}, {0, 0, 0}), 0)),
            camera.width * camera.height - cv::countNonZero(mask));
}

TEST(TexturedWorld, TexturesAreSeededAndContrasted) {
  const TextureOptions options;
  Rng a(5), b(5), c(6);
  const cv::Mat ta = MakeTexture(200, 100, options, &a);
  const cv::Mat tb = MakeTexture(200, 100, options, &b);
  const cv::Mat tc = MakeTexture(200, 100, options, &c);
  EXPECT_EQ(cv::norm(ta, tb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ta, tc, cv::NORM_INF), 50.0);
  cv::Scalar mean, deviation;
  cv::meanStdDev(ta, mean, deviation);
  EXPECT_GT(deviation[0], 30.0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(ta, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 255.0);
}

TEST(ArcTrajectory, LooksAtTheTargetFromTheRadius) {
  ArcOptions options;
  const std::vector<StampedPose> poses = ArcTrajectory(options);
  ASSERT_EQ(static_cast<int>(poses.size()), options.frames);
  EXPECT_EQ(poses[1].t_ns - poses[0].t_ns, kNsPerSecond / 20);
  for (const StampedPose& p : poses) {
    const Eigen::Vector3d target_cam = p.world_from_cam.Inverse() * options.target_m;
    EXPECT_NEAR(target_cam.x(), 0.0, 1e-9);
    EXPECT_NEAR(target_cam.y(), 0.0, 1e-9);
    const Eigen::Vector3d offset = p.world_from_cam.translation - options.target_m;
    EXPECT_NEAR(offset.head<2>().norm(), options.radius_m, 1e-9);
  }
}

}  // namespace
}  // namespace ptisim::slam::synthetic
