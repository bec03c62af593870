// ptisim snapshot: one view of a scene with every ground-truth layer.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>

#include "sim/render/renderer.h"
#include "slam/core/error.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/core/transform.h"
#include "slam/frontend/orb_extractor.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

struct SnapshotOptions {
  SceneOptions scene;
  RenderCliOptions render;
  std::string from, look_at, camera;
  std::string out;
  bool force = false;
};

slam::Rigid3d CameraPose(const SnapshotOptions& o) {
  if (!o.camera.empty()) {
    const std::vector<double> v = ParseNumbers(o.camera, "--camera", 6);
    return slam::FromYawPitchRoll({v[0], v[1], v[2]}, v[3], v[4], v[5]);
  }
  const std::vector<double> f = ParseNumbers(o.from, "--from", 3);
  const std::vector<double> t = ParseNumbers(o.look_at, "--look-at", 3);
  const Eigen::Vector3d eye(f[0], f[1], f[2]), target(t[0], t[1], t[2]);
  const Eigen::Vector3d d = target - eye;
  if (d.norm() < 1e-6 || d.normalized().cross(Eigen::Vector3d::UnitZ()).norm() < 1e-6) {
    throw slam::InputError(
        slam::InputLocation{"--look-at", 0, 0, ""},
        "target must differ from --from and not be straight above or below it");
  }
  return slam::LookAt(eye, target);
}

void Run(const SnapshotOptions& o) {
  CheckSets(o.scene.sets, kSceneSetPrefixes);
  const slam::Camera camera = o.render.MakeCamera();
  const slam::Rigid3d pose = CameraPose(o);
  const sim::SunSky sun_sky = MakeSunSky(o.render);
  slam::StagedOutputDir out({o.out, o.force, {ResolveDataPath(o.scene.scene)}});
  const sim::Scene scene = LoadScene(o.scene);
  const sim::Renderer renderer(scene, MakeRendererOptions(o.render, o.scene.seed));
  sim::RenderRequest request;
  request.camera = camera;
  request.world_from_cam = pose;
  request.sun_sky = sun_sky;
  const sim::RenderedFrame frame = renderer.Render(request);
  WriteFrameLayers(frame, out.staging(), "");
  slam::WriteOrbSlamCameraYaml(out.Path("camera.yaml"), camera, 20.0,
                               slam::OrbExtractor::Options{}.AsOrbSlamSettings());
  slam::WriteTumTrajectory(out.Path("pose.txt"), {{0, pose}},
                           "timestamp tx ty tz qx qy qz qw (world_from_cam, ENU metres)");
  out.Commit();
  std::printf("wrote %s (%dx%d)\n", o.out.c_str(), camera.width, camera.height);
}

}  // namespace

void AddSnapshotCommand(CLI::App* app) {
  auto options = std::make_shared<SnapshotOptions>();
  CLI::App* cmd =
      app->add_subcommand("snapshot", "Render one view of a scene with all ground truth");
  options->scene.AddTo(cmd);
  options->render.AddTo(cmd);
  auto* from =
      cmd->add_option("--from", options->from, "camera position \"x y z\", ENU metres");
  auto* look =
      cmd->add_option("--look-at", options->look_at, "target \"x y z\", ENU metres");
  auto* cam = cmd->add_option(
      "--camera", options->camera,
      "\"x y z yaw pitch roll\": position (m) and angles (deg; yaw from east, "
      "counter-clockwise; pitch up positive)");
  from->needs(look);
  look->needs(from);
  cam->excludes(from)->excludes(look);
  cmd->add_option("--out", options->out, "output folder")->required();
  cmd->add_flag("--force", options->force, "replace an existing output folder");
  cmd->callback([options, cmd] {
    if (options->camera.empty() && options->from.empty()) {
      throw CLI::ValidationError("snapshot", "give --from and --look-at, or --camera");
    }
    Run(*options);
  });
}

}  // namespace ptisim::tools
