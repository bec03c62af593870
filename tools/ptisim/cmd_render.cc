// ptisim render: fly a plan over a scene under a lighting scenario and write
// every frame with exact ground truth (TUM and/or EuRoC layout).

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <tbb/task_group.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/dataset/sequence_writer.h"
#include "sim/flight/flight_plan.h"
#include "sim/lighting/exposure_controller.h"
#include "sim/lighting/lighting.h"
#include "sim/lighting/lighting_record.h"
#include "sim/render/renderer.h"
#include "sim/segmenter/segmenter.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

struct RenderOptions {
  SceneOptions scene;
  std::string plan = "flightplans/circumvolant.yaml";
  std::string lighting = "scenes/lighting/normal.yaml";
  std::string size = "640x480";
  double hfov_deg = 78.0;
  int samples_per_pixel = 1;
  int frames = 0;  // 0: the whole plan
  int stride = 1;  // render every stride-th camera frame (previews)
  std::string format = "both";
  std::string segmenter = "segnet-paper";
  double survey_sigma_m = 0.02;
  std::string out;
  bool force = false;
  bool quiet = false;
};

// One progress line, rewritten in place on a terminal; silent otherwise
// (CI logs get the summary only).
class Progress {
 public:
  Progress(int total, bool quiet)
      : total_(total),
        enabled_(!quiet && isatty(STDERR_FILENO) && std::getenv("CI") == nullptr),
        start_(std::chrono::steady_clock::now()) {}
  void Update(int done) {
    if (!enabled_) return;
    const double s = Seconds();
    const double fps = done / std::max(s, 1e-9);
    std::fprintf(stderr, "\rrender: frame %d/%d  %.1f frames/s  ETA %.0f s   ", done,
                 total_, fps, (total_ - done) / std::max(fps, 1e-9));
  }
  void Finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  int total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
};

nlohmann::json Configuration(const RenderOptions& o, const sim::Scene& scene,
                             int frames) {
  nlohmann::json c;
  c["seed"] = o.scene.seed;
  c["scene"] = o.scene.scene;
  c["scene_name"] = scene.name;
  c["plan"] = o.plan;
  c["lighting"] = o.lighting;
  c["set"] = o.scene.sets;
  c["size"] = o.size;
  c["hfov_deg"] = o.hfov_deg;
  c["samples_per_pixel"] = o.samples_per_pixel;
  c["frames"] = frames;
  c["stride"] = o.stride;
  c["segmenter"] = o.segmenter;
  c["survey_sigma_m"] = o.survey_sigma_m;
  return c;
}

void Run(RenderOptions o) {
  const std::vector<slam::YamlOverride> overrides = ParseOverrides(o.scene.sets);
  if (o.format != "tum" && o.format != "euroc" && o.format != "both") {
    throw slam::InputError(slam::InputLocation{"--format", 0, 0, ""},
                           "expected tum, euroc or both");
  }
  int width = 0, height = 0;
  ParseSize(o.size, "--size", &width, &height);
  const slam::Camera camera = slam::Camera::FromFov(width, height, o.hfov_deg);

  // Inputs first, so bad files fail before anything is written.
  const sim::FlightPlan plan = sim::LoadFlightPlan(ResolveDataPath(o.plan), overrides);
  if (!o.scene.scene_given && !plan.scene.empty()) o.scene.scene = plan.scene;
  sim::Lighting::Options lighting_options =
      sim::LoadLightingOptions(ResolveDataPath(o.lighting), overrides);
  lighting_options.seed = o.scene.seed;
  const sim::SimulatedSegmenter segmenter(sim::SimulatedSegmenter::Profile(o.segmenter));

  const sim::Scene scene = LoadScene(o.scene);
  sim::Renderer::Options render_options;
  render_options.samples_per_pixel = o.samples_per_pixel;
  render_options.seed = o.scene.seed;
  const sim::Renderer renderer(scene, render_options);
  const sim::Trajectory trajectory =
      sim::BuildTrajectory(plan, {&scene,
                                  [&](const Eigen::Vector3d& p, double max_m) {
                                    return renderer.DistanceToGeometry(p, max_m);
                                  },
                                  o.scene.seed});
  const sim::Lighting lighting(lighting_options, scene.anchor);
  sim::ExposureController exposure(lighting_options.exposure);

  const int available = (trajectory.FrameCount() + o.stride - 1) / o.stride;
  const int frames = o.frames > 0 ? std::min(o.frames, available) : available;
  sim::SequenceWriter::Options writer_options;
  writer_options.tum = o.format != "euroc";
  writer_options.euroc = o.format != "tum";
  writer_options.fps = plan.camera.rate_hz / o.stride;
  writer_options.survey_sigma_m = o.survey_sigma_m;
  writer_options.seed = o.scene.seed;
  sim::SequenceWriter writer(o.out, o.force, writer_options, camera);

  Progress progress(frames, o.quiet);
  tbb::task_group writing;  // frame k is written while frame k + 1 renders
  sim::RenderedFrame frame[2];
  cv::Mat segmentation[2];
  double metered = 0.0;
  std::vector<cv::Mat> thumbs;
  for (int k = 0; k < frames; ++k) {
    const sim::FramePoses poses = trajectory.Frame(k * o.stride);
    const double t_s = slam::NsToSeconds(poses.t_ns);
    sim::RenderRequest request;
    request.camera = camera;
    request.world_from_cam = poses.world_from_cam;
    if (plan.camera.exposure_s > 0.0 && o.samples_per_pixel > 1) {
      request.world_from_cam_shutter_close = poses.world_from_cam_shutter_close;
    }
    request.sun_sky = lighting.At(t_s);
    request.t_ns = poses.t_ns;
    request.frame_index = static_cast<uint64_t>(k);
    // Cameras meter on the previous frame; the first frame meters itself.
    request.exposure_gain = k == 0 ? 0.0 : exposure.Update(t_s, metered);
    sim::RenderedFrame& f = frame[k % 2];
    renderer.Render(request, &f);
    if (k == 0) exposure.Update(t_s, f.metered_gain);
    metered = f.metered_gain;
    segmentation[k % 2] = segmenter.Segment(f, o.scene.seed, static_cast<uint64_t>(k));

    sim::LightingRecord record =
        sim::MakeLightingRecord(t_s, request.sun_sky, f.exposure_gain);
    record.sun_angle_deg =
        sim::SunRelativeToLook(request.sun_sky,
                               poses.world_from_cam.RotationMatrix().col(2))
            .angle_deg;
    const sim::MotionState motion = trajectory.EvaluateNs(poses.t_ns);
    const sim::FrameTruth truth{motion.velocity_mps, motion.angular_velocity_radps};
    writing.wait();
    writing.run([&writer, &f, &segmentation, k, truth, record] {
      writer.AddFrame(f, segmentation[k % 2], truth, record);
    });
    // Four evenly spaced frames make the contact sheet.
    if (k * 4 / frames != (k + 1) * 4 / frames || frames < 4) {
      cv::Mat thumb;
      cv::resize(f.rgb, thumb, cv::Size(320, 320 * height / width), 0, 0, cv::INTER_AREA);
      if (thumbs.size() < 4) thumbs.push_back(thumb);
    }
    progress.Update(k + 1);
  }
  writing.wait();
  progress.Finish();
  const double render_s = progress.Seconds();
  if (!thumbs.empty()) {
    cv::Mat sheet;
    cv::hconcat(thumbs, sheet);
    slam::WriteImage(writer.staging() + "/contact_sheet.png", sheet);
  }
  writer.Commit(scene, Configuration(o, scene, frames).dump());
  std::printf(
      "wrote %s: %d frames %dx%d (%s) in %.1f s, %.1f frames/s including writing\n",
      o.out.c_str(), frames, width, height, o.format.c_str(), render_s,
      frames / render_s);
}

}  // namespace

void AddRenderCommand(CLI::App* app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app->add_subcommand(
      "render",
      "Fly a plan under a lighting scenario and write the sequence with ground truth");
  o->scene.AddTo(cmd);
  cmd->add_option("--plan", o->plan, "flight plan YAML (flightplans/*.yaml)")
      ->capture_default_str();
  cmd->add_option("--lighting", o->lighting,
                  "lighting scenario YAML (scenes/lighting/*.yaml)")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
  cmd->add_option("--hfov", o->hfov_deg, "horizontal field of view, degrees")
      ->check(CLI::Range(5.0, 170.0))
      ->capture_default_str();
  cmd->add_option("--spp", o->samples_per_pixel,
                  "samples per pixel (> 1 adds motion blur)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--frames", o->frames, "render only the first K frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stride", o->stride, "keep every N-th camera frame (previews)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--format", o->format, "tum, euroc or both")->capture_default_str();
  cmd->add_option("--segmenter", o->segmenter,
                  "simulated segmenter profile (perfect, segnet-paper, noisy, poor)")
      ->capture_default_str();
  cmd->add_option("--survey-sigma", o->survey_sigma_m, "survey error per axis, metres")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--force", o->force, "replace an existing output folder");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
