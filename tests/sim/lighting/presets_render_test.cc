// The presets do to rendered images of the default rooftop scene what their
// comments say: the against_sun sun clears the background buildings and is in
// the frame, and flashes make the glazed insulators glint.

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/lighting/lighting.h"
#include "sim/render/renderer.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/transform.h"
#include "tests/testing/synthetic_scenes.h"

namespace ptisim::sim {
namespace {

Lighting LoadPreset(const std::string& name, const GeodeticAnchor& anchor) {
  return Lighting(LoadLightingOptions("scenes/lighting/" + name + ".yaml"), anchor);
}

// Camera positions of a handheld sweep facing the tower from the west: 4 m
// out, 1.5 m up, +-1 m side to side (sim/flight/handheld.h defaults).
std::vector<Eigen::Vector3d> SweepPositions() {
  std::vector<Eigen::Vector3d> p;
  for (double y = -1.0; y <= 1.001; y += 0.25) p.emplace_back(-4.0, y, 1.5);
  return p;
}

TEST(PresetsRender, AgainstSunClearsTheRooftopBuildings) {
  const SunSky sun = LoadPreset("against_sun", GeodeticAnchor{}).At(0.0);
  const Eigen::Vector3d d = sun.sun_direction.normalized();
  int clear_seeds = 0;
  bool seed1_clear = false;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const Scene scene = BuildScene(LoadSceneSpec(testing::DefaultScenePath()), seed);
    Renderer::Options options;
    options.num_threads = 2;
    const Renderer renderer(scene, options);
    bool clear = true;
    for (const Eigen::Vector3d& eye : SweepPositions()) {
      // Start past the tower (6 m east): only the background may block.
      const Eigen::Vector3d start = eye + d * (6.0 / d.x());
      if (renderer.CastRay(start, d)) clear = false;
    }
    std::printf("seed %2d: sun %s\n", static_cast<int>(seed),
                clear ? "clear" : "blocked");
    clear_seeds += clear;
    if (seed == 1) seed1_clear = clear;
  }
  std::printf("against_sun sun clear of the buildings for %d of 12 seeds\n", clear_seeds);
  EXPECT_TRUE(seed1_clear);
  EXPECT_GE(clear_seeds, 8);
}

TEST(PresetsRender, AgainstSunIsInTheFrameAndFlashesMakeGlints) {
  const Scene scene = BuildScene(LoadSceneSpec(testing::DefaultScenePath()), 1);
  Renderer::Options options;
  options.num_threads = 2;
  const Renderer renderer(scene, options);
  const slam::Camera camera = slam::Camera::FromFov(320, 240, 81.0);  // 94 deg diagonal
  const Eigen::Vector3d target(0.0, 0.0, 1.35);

  const Lighting against = LoadPreset("against_sun", scene.anchor);
  const Lighting normal = LoadPreset("normal", scene.anchor);
  for (const Eigen::Vector3d& eye : SweepPositions()) {
    RenderRequest request;
    request.camera = camera;
    request.world_from_cam = slam::LookAt(eye, target);
    request.exposure_gain = 0.0;  // meter each frame
    request.sun_sky = against.At(0.0);
    const RenderedFrame a = renderer.Render(request);
    request.sun_sky = normal.At(0.0);
    const RenderedFrame n = renderer.Render(request);
    const double sat_a =
        cv::countNonZero(a.saturated) / static_cast<double>(a.gray.total());
    const double sat_n =
        cv::countNonZero(n.saturated) / static_cast<double>(n.gray.total());
    // The sun projects into the image (pinhole, no distortion).
    const Eigen::Vector3d sun_cam = request.world_from_cam.RotationMatrix().transpose() *
                                    against.At(0.0).sun_direction.normalized();
    const std::optional<Eigen::Vector2d> px = camera.ImgFromCam(sun_cam);
    const SunInView v = SunRelativeToLook(against.At(0.0), (target - eye).normalized());
    std::printf(
        "y %+.2f: sun %.1f deg off axis at pixel (%.0f, %.0f), saturated "
        "against_sun %.4f normal %.4f\n",
        eye.y(), v.angle_deg, px ? px->x() : -1.0, px ? px->y() : -1.0, sat_a, sat_n);
    ASSERT_TRUE(px.has_value());
    EXPECT_TRUE(camera.InImage(*px, 10.0));
    EXPECT_GT(sat_a, 1e-3);  // the sun disc and its bloom
    EXPECT_LT(sat_n, 1e-3);
  }

  // Flashes: glint pixels at each flash peak against the same view in steady
  // light a moment before.
  const Lighting flashes = LoadPreset("flashes", scene.anchor);
  int peaks = 0;
  double glint_flash = 0.0, glint_steady = 0.0;
  double previous = 1.0;
  bool rising = false;
  for (double t = 0.0; t < 30.0 && peaks < 8; t += 0.005) {
    const double level = flashes.SunLevelAt(t);
    if (rising && level < previous) {  // just past a peak
      const double a = 0.7 * peaks;
      RenderRequest request;
      request.camera = camera;
      request.world_from_cam =
          slam::LookAt({3.0 * std::cos(a), 3.0 * std::sin(a), 1.7}, target);
      request.exposure_gain = 1.2;  // fixed, so the flash shows
      request.sun_sky = flashes.At(t - 0.005);
      glint_flash += cv::countNonZero(renderer.Render(request).glint);
      double t_steady = t - 0.5 * flashes.options().flashes.duration_s;
      while (flashes.SunLevelAt(t_steady) > 1.0) t_steady -= 0.01;
      request.sun_sky = flashes.At(t_steady);
      glint_steady += cv::countNonZero(renderer.Render(request).glint);
      ++peaks;
    }
    rising = level > previous;
    previous = level;
  }
  std::printf(
      "flashes: %d peaks, glint pixels %.0f at the peaks vs %.0f steady (x%.2f)\n", peaks,
      glint_flash, glint_steady, glint_flash / std::max(glint_steady, 1.0));
  EXPECT_EQ(peaks, 8);
  EXPECT_GT(glint_flash, 1.5 * glint_steady);
}

}  // namespace
}  // namespace ptisim::sim
