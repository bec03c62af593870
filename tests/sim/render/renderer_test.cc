#include "sim/render/renderer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/scene/mesh_builder.h"
#include "slam/core/transform.h"
#include "tests/testing/synthetic_scenes.h"

namespace ptisim::sim {
namespace {

slam::Camera DistortedCamera(int w = 320, int h = 240) {
  slam::Camera c = slam::Camera::FromFov(w, h, 70.0);
  c.k1 = -0.2;
  c.k2 = 0.05;
  c.p1 = 0.001;
  c.p2 = -0.0005;
  return c;
}

RenderRequest LookEast(const slam::Camera& camera) {
  RenderRequest r;
  r.camera = camera;
  r.world_from_cam = slam::FromYawPitchRoll(Eigen::Vector3d::Zero(), 0.0, 0.0, 0.0);
  return r;
}

TEST(Renderer, PlaneAtKnownDistanceRendersThatDepthEverywhere) {
  const Scene scene = testing::MakePlaneScene(5.0);
  const Renderer renderer(scene, Renderer::Options{});
  const RenderedFrame f = renderer.Render(LookEast(DistortedCamera()));
  double max_err = 0.0;
  for (int y = 0; y < f.depth.rows; ++y) {
    for (int x = 0; x < f.depth.cols; ++x) {
      max_err = std::max(max_err, std::abs(f.depth.at<float>(y, x) - 5.0));
      ASSERT_EQ(f.instance.at<uint16_t>(y, x), 1);
      ASSERT_EQ(f.object_class.at<uint8_t>(y, x),
                static_cast<uint8_t>(ObjectClass::kGround));
    }
  }
  EXPECT_LT(max_err, 1e-4);
}

TEST(Renderer, SphereSilhouetteMatchesCameraModel) {
  const Eigen::Vector3d centre(6.0, 0.7, -0.4);
  const double radius = 1.2;
  const Scene scene = testing::MakeSphereScene(centre, radius);
  const slam::Camera camera = DistortedCamera();
  const Renderer renderer(scene, Renderer::Options{});
  const RenderRequest request = LookEast(camera);
  const RenderedFrame f = renderer.Render(request);
  const slam::Rigid3d cam_from_world = request.world_from_cam.Inverse();
  const Eigen::Vector3d c_cam = cam_from_world * centre;
  int inside = 0, mismatches = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d ray = camera.CamFromImg(Eigen::Vector2d(x, y)).normalized();
      // Closed form: the ray passes within `radius` of the centre.
      const double miss = (c_cam - c_cam.dot(ray) * ray).norm();
      const bool expect_hit = miss < radius;
      // Skip the thin band where tessellation may differ from the sphere.
      if (std::abs(miss - radius) < 0.004 * radius) continue;
      const bool hit = f.instance.at<uint16_t>(y, x) == 7;
      inside += expect_hit;
      mismatches += expect_hit != hit;
      if (expect_hit && hit) {
        // Depth of the first intersection, along the optical axis.
        const double t = c_cam.dot(ray) - std::sqrt(radius * radius - miss * miss);
        EXPECT_NEAR(f.depth.at<float>(y, x), t * ray.z(), 2e-3);
      }
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_EQ(mismatches, 0);
}

TEST(Renderer, ProjectedScenePointLandsOnItsPixelWithItsId) {
  const Scene scene = testing::MakeTwoBoxScene();
  const slam::Camera camera = DistortedCamera(640, 480);
  const Renderer renderer(scene, Renderer::Options{});
  RenderRequest request;
  request.camera = camera;
  request.world_from_cam = slam::LookAt({4.0, -3.0, 1.5}, {1.2, 0.4, 0.5});
  const RenderedFrame f = renderer.Render(request);
  const slam::Rigid3d cam_from_world = request.world_from_cam.Inverse();
  // Face centres of both boxes that face the camera (the -y faces).
  const Eigen::Vector3d points[] = {{0.5, 0.0, 1.0}, {2.25, 0.0, 0.25}, {1.0, 0.5, 1.0}};
  const uint16_t ids[] = {3, 9, 3};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d p_cam = cam_from_world * points[i];
    const auto pixel = camera.ImgFromCam(p_cam);
    ASSERT_TRUE(pixel.has_value());
    const int x = static_cast<int>(std::lround(pixel->x())),
              y = static_cast<int>(std::lround(pixel->y()));
    ASSERT_TRUE(camera.InImage(*pixel));
    EXPECT_EQ(f.instance.at<uint16_t>(y, x), ids[i]) << "point " << i;
    // The pixel centre is within half a pixel of the point: depth agrees to
    // the slope over that offset.
    EXPECT_NEAR(f.depth.at<float>(y, x), p_cam.z(), 0.02) << "point " << i;
  }
}

TEST(Renderer, SkyHasInfiniteDepthAndNoId) {
  const Scene scene = testing::MakePlaneScene(5.0, 1.0);  // a small plane ahead
  const Renderer renderer(scene, Renderer::Options{});
  const RenderedFrame f = renderer.Render(LookEast(slam::Camera::FromFov(160, 120, 60)));
  EXPECT_TRUE(std::isinf(f.depth.at<float>(0, 0)));
  EXPECT_EQ(f.instance.at<uint16_t>(0, 0), 0);
  EXPECT_EQ(f.instance.at<uint16_t>(60, 80), 1);
}

TEST(Renderer, SameSeedGivesIdenticalBytesOnAnyThreadCount) {
  const Scene scene = testing::MakeTwoBoxScene();
  Renderer::Options options;
  options.samples_per_pixel = 4;
  RenderRequest request;
  request.camera = DistortedCamera();
  request.world_from_cam = slam::LookAt({4.0, -3.0, 1.5}, {1.2, 0.4, 0.5});
  request.world_from_cam_shutter_close = slam::LookAt({4.05, -3.0, 1.5}, {1.2, 0.4, 0.5});
  const RenderedFrame a = Renderer(scene, options).Render(request);
  options.num_threads = 1;
  const RenderedFrame b = Renderer(scene, options).Render(request);
  EXPECT_EQ(cv::norm(a.rgb, b.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  options.seed = 2;
  const RenderedFrame c = Renderer(scene, options).Render(request);
  EXPECT_GT(cv::norm(a.rgb, c.rgb, cv::NORM_L1), 0.0);
}

TEST(Renderer, ShadowedGroundIsDarker) {
  Scene scene = testing::MakeTwoBoxScene();
  // A ground plane under the boxes.
  Mesh ground;
  ground.name = "ground";
  ground.instance_id = 20;
  ground.object_class = ObjectClass::kGround;
  ground.material = 1;
  MeshBuilder(&ground).AddQuad({-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0});
  scene.meshes.push_back(ground);
  Renderer::Options options;
  options.sensor.noise = false;
  RenderRequest request;
  request.camera = slam::Camera::FromFov(320, 240, 60);
  request.world_from_cam = slam::LookAt({0.5, 7.0, 5.0}, {0.5, 1.0, 0.0});
  request.sun_sky.sun_direction =
      Eigen::Vector3d(0.0, -1.0, 1.0).normalized();  // from the south
  request.exposure_gain = 0.5;
  const RenderedFrame lit = Renderer(scene, options).Render(request);
  options.shadows = false;
  const RenderedFrame unshadowed = Renderer(scene, options).Render(request);
  // The tower box casts its shadow northwards onto the ground behind it
  // (y in 1..3 m); compare a ground point there.
  const slam::Rigid3d cam_from_world = request.world_from_cam.Inverse();
  const auto px =
      *request.camera.ImgFromCam(cam_from_world * Eigen::Vector3d(0.5, 1.6, 0.0));
  const int x = static_cast<int>(std::lround(px.x())),
            y = static_cast<int>(std::lround(px.y()));
  ASSERT_EQ(lit.instance.at<uint16_t>(y, x), 20);
  EXPECT_LT(lit.gray.at<uint8_t>(y, x) + 20, unshadowed.gray.at<uint8_t>(y, x));
}

TEST(Renderer, CloudShadowsCoverAboutTheirCoverage) {
  Scene scene = testing::MakePlaneScene(5.0);
  // Turn the plane into ground seen from above: rotate it to z = 0.
  for (Eigen::Vector3f& p : scene.meshes[0].positions)
    p = Eigen::Vector3f(p.y(), p.z(), p.x() - 5.0f);
  for (Eigen::Vector3f& n : scene.meshes[0].normals)
    n = Eigen::Vector3f(n.y(), n.z(), n.x());
  Renderer::Options options;
  options.sensor.noise = false;
  const Renderer renderer(scene, options);
  RenderRequest request;
  request.camera = slam::Camera::FromFov(160, 120, 60);
  request.world_from_cam = slam::LookAt({0, -0.01, 30}, {0, 0, 0});
  request.sun_sky.sun_direction = Eigen::Vector3d(0.2, 0.1, 1.0).normalized();
  request.exposure_gain = 0.3;
  const RenderedFrame clear = renderer.Render(request);
  request.sun_sky.cloud_coverage = 0.5f;
  request.sun_sky.cloud_scale_m = 4.0f;
  const RenderedFrame cloudy = renderer.Render(request);
  const int darker = cv::countNonZero(cloudy.gray + 15 < clear.gray);
  const double fraction = darker / static_cast<double>(clear.gray.total());
  EXPECT_GT(fraction, 0.25);
  EXPECT_LT(fraction, 0.75);
  // Drift moves the shadows.
  request.sun_sky.cloud_offset_m = Eigen::Vector2f(3.0f, 1.0f);
  const RenderedFrame drifted = renderer.Render(request);
  EXPECT_GT(cv::norm(drifted.gray, cloudy.gray, cv::NORM_L1), 0.0);
}

TEST(Renderer, DistanceToGeometryAndCastRay) {
  const Scene scene = testing::MakePlaneScene(5.0);
  const Renderer renderer(scene, Renderer::Options{});
  EXPECT_NEAR(renderer.DistanceToGeometry({1.0, 0.0, 0.0}, 100.0), 4.0, 1e-5);
  EXPECT_NEAR(renderer.DistanceToGeometry({1.0, 0.0, 0.0}, 2.0), 2.0, 1e-6);  // capped
  EXPECT_NEAR(*renderer.CastRay({0, 0, 0}, {1, 0, 0}), 5.0, 1e-5);
  EXPECT_FALSE(renderer.CastRay({0, 0, 0}, {-1, 0, 0}).has_value());
}

}  // namespace
}  // namespace ptisim::sim
