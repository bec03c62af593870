// Acceptance: a feature-based SLAM finds well-spread ORB corners in every
// view around the default scene (plain OpenCV ORB, the paper's settings).

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include "sim/render/renderer.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/transform.h"
#include "tests/testing/synthetic_scenes.h"

namespace ptisim::sim {
namespace {

TEST(Trackability, OrbFindsSpreadCornersAroundTheDefaultScene) {
  const Scene scene = BuildScene(LoadSceneSpec(testing::DefaultScenePath()), 1);
  const Renderer renderer(scene, Renderer::Options{});
  const slam::Camera camera = slam::Camera::FromFov(640, 480, 78.0);
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1500, 1.2f, 8);
  int worst_keypoints = 1 << 30, worst_cells = 48;
  for (int view = 0; view < 36; ++view) {
    const double a = view * 10.0 * M_PI / 180.0;
    RenderRequest request;
    request.camera = camera;
    request.world_from_cam =
        slam::LookAt({3.0 * std::cos(a), 3.0 * std::sin(a), 1.7}, {0, 0, 1.35});
    request.sun_sky.sun_direction = SunDirectionFromAzEl(135.0, 45.0);
    request.frame_index = view;
    const RenderedFrame f = renderer.Render(request);
    std::vector<cv::KeyPoint> keypoints;
    orb->detect(f.gray, keypoints);
    bool cell[6][8] = {};
    for (const cv::KeyPoint& k : keypoints) {
      cell[std::min(5, static_cast<int>(k.pt.y * 6 / camera.height))]
          [std::min(7, static_cast<int>(k.pt.x * 8 / camera.width))] = true;
    }
    int cells = 0;
    for (auto& row : cell) {
      for (bool c : row) cells += c;
    }
    std::printf("view %2d (%3d deg): %4zu keypoints, %2d/48 cells\n", view, view * 10,
                keypoints.size(), cells);
    worst_keypoints = std::min(worst_keypoints, static_cast<int>(keypoints.size()));
    worst_cells = std::min(worst_cells, cells);
  }
  std::printf("worst view: %d keypoints, %d/48 cells\n", worst_keypoints, worst_cells);
  EXPECT_GE(worst_keypoints, 1000);
  EXPECT_GE(worst_cells, 24);
}

}  // namespace
}  // namespace ptisim::sim
