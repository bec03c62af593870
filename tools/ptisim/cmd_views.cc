// ptisim views: the default views of a scene (side light, backlight with
// glare, a specular flash on the insulators) with all layers, plus a contact
// sheet. The demo's main job until flight plans exist.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <opencv2/imgproc.hpp>

#include "sim/render/renderer.h"
#include "slam/core/image_io.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/core/transform.h"
#include "slam/frontend/orb_extractor.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

// A camera on an orbit about the tower and a sun placed relative to where
// the camera looks.
struct ViewSpec {
  const char* name;
  double orbit_deg;       // camera position angle about the tower, from east, CCW
  double sun_offset_deg;  // sun azimuth minus the camera's compass heading
  double sun_elevation_deg;
};

// The flash view's sun is searched for (see FindFlashSun); its numbers here
// are only the starting guess.
constexpr ViewSpec kViews[] = {
    {"side_light", 250.0, 80.0, 40.0},
    {"backlight", 20.0, 8.0, 16.0},
    {"flash", 225.0, 0.0, 47.0},
};

// Insulator pixels marked as specular glints (and also saturated, if asked).
int InsulatorGlints(const sim::RenderedFrame& f, bool saturated_only = false) {
  int n = 0;
  for (int y = 0; y < f.glint.rows; ++y) {
    for (int x = 0; x < f.glint.cols; ++x) {
      n += f.glint.at<uint8_t>(y, x) != 0 &&
           (!saturated_only || f.saturated.at<uint8_t>(y, x) != 0) &&
           f.object_class.at<uint8_t>(y, x) ==
               static_cast<uint8_t>(sim::ObjectClass::kInsulator);
    }
  }
  return n;
}

// The sun direction (over a coarse azimuth/elevation grid, at low
// resolution) that makes the most insulator pixels flash to saturation.
Eigen::Vector3d FindFlashSun(const sim::Renderer& renderer, const slam::Camera& camera,
                             sim::RenderRequest request) {
  request.camera = camera.Scaled(0.25);
  Eigen::Vector3d best = request.sun_sky.sun_direction;
  int best_count = -1;
  for (double az = 0.0; az < 360.0; az += 15.0) {
    for (double el = 10.0; el <= 70.0; el += 7.5) {
      request.sun_sky.sun_direction = sim::SunDirectionFromAzEl(az, el);
      const int count = InsulatorGlints(renderer.Render(request), true);
      if (count > best_count) {
        best_count = count;
        best = request.sun_sky.sun_direction;
      }
    }
  }
  return best;
}

struct ViewsOptions {
  SceneOptions scene;
  RenderCliOptions render;
  double radius_m = 3.0, height_m = 1.7, target_height_m = 1.35;
  std::string out;
  bool force = false;
};

void Run(const ViewsOptions& o) {
  CheckSets(o.scene.sets, kSceneSetPrefixes);
  const slam::Camera camera = o.render.MakeCamera();
  slam::StagedOutputDir out({o.out, o.force, {ResolveDataPath(o.scene.scene)}});
  const sim::Scene scene = LoadScene(o.scene);
  const sim::Renderer renderer(scene, MakeRendererOptions(o.render, o.scene.seed));
  std::vector<cv::Mat> thumbs;
  uint64_t index = 0;
  for (const ViewSpec& v : kViews) {
    const double a = v.orbit_deg * M_PI / 180.0;
    const Eigen::Vector3d eye(o.radius_m * std::cos(a), o.radius_m * std::sin(a),
                              o.height_m);
    const Eigen::Vector3d target(0.0, 0.0, o.target_height_m);
    const Eigen::Vector3d look = target - eye;
    const double heading_deg = std::atan2(look.x(), look.y()) * 180.0 / M_PI;
    sim::RenderRequest request;
    request.camera = camera;
    request.world_from_cam = slam::LookAt(eye, target);
    request.sun_sky.sun_direction =
        sim::SunDirectionFromAzEl(heading_deg + v.sun_offset_deg, v.sun_elevation_deg);
    request.frame_index = index++;
    if (std::string(v.name) == "flash") {
      request.sun_sky.sun_direction = FindFlashSun(renderer, camera, request);
    }
    const sim::RenderedFrame frame = renderer.Render(request);
    WriteFrameLayers(frame, out.staging(), std::string(v.name) + "_");
    const double n = static_cast<double>(camera.width) * camera.height;
    std::printf(
        "%-11s sun elevation %4.1f deg  saturated %5.2f %%  glint %5.2f %% (%d on "
        "insulators)"
        "  gain %.3f\n",
        v.name, request.sun_sky.SunElevationDeg(),
        100.0 * cv::countNonZero(frame.saturated) / n,
        100.0 * cv::countNonZero(frame.glint) / n, InsulatorGlints(frame),
        frame.exposure_gain);
    cv::Mat thumb;
    cv::resize(frame.rgb, thumb, cv::Size(320, 320 * camera.height / camera.width), 0, 0,
               cv::INTER_AREA);
    thumbs.push_back(thumb);
  }
  cv::Mat sheet;
  cv::hconcat(thumbs, sheet);
  slam::WriteImage(out.Path("contact_sheet.png"), sheet);
  slam::WriteOrbSlamCameraYaml(out.Path("camera.yaml"), camera, 20.0,
                               slam::OrbExtractor::Options{}.AsOrbSlamSettings());
  out.Commit();
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void AddViewsCommand(CLI::App* app) {
  auto options = std::make_shared<ViewsOptions>();
  CLI::App* cmd = app->add_subcommand(
      "views",
      "Render the default views (side light, backlight, specular flash) of a scene");
  options->scene.AddTo(cmd);
  options->render.AddTo(cmd);
  // Bounds: the camera stays outside the miniature's footprint and within a
  // few hundred metres of the tower, where the scene's ground and sky hold.
  cmd->add_option("--radius-m,--radius", options->radius_m, "orbit radius, metres")
      ->check(FiniteRange(0.1, 1000.0, "m"))
      ->capture_default_str();
  cmd->add_option("--height-m,--height", options->height_m, "camera height, metres")
      ->check(FiniteRange(-100.0, 1000.0, "m"))
      ->capture_default_str();
  cmd->add_option("--target-height-m,--target-height", options->target_height_m,
                  "look-at height, metres")
      ->check(FiniteRange(-100.0, 1000.0, "m"))
      ->capture_default_str();
  cmd->add_option("--out", options->out, "output folder")->required();
  cmd->add_flag("--force", options->force, "replace an existing output folder");
  cmd->callback([options] { Run(*options); });
}

}  // namespace ptisim::tools
