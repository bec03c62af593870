// ptisim render: fly a plan over a scene under a lighting scenario and write
// every frame with exact ground truth (TUM and/or EuRoC layout).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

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
#include "sim/sensors/imu.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/core/json_text.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/progress.h"
#include "tools/ptisim/simulation.h"

namespace ptisim::tools {
namespace {

struct RenderOptions {
  SimulationOptions sim;
  int frames = 0;  // 0: the whole plan
  int stride = 1;  // render every stride-th camera frame (previews)
  std::string format = "both";
  double survey_sigma_m = 0.02;
  double imu_rate_hz = 200.0;      // 0: no IMU
  std::string imu_noise = "mems";  // mems (consumer MEMS densities) or none
  std::string out;
  bool force = false;
  bool quiet = false;
};

// The layouts of --format: a comma list of tum, euroc, rosbag; both (tum and
// euroc) and all.
struct Layouts {
  bool tum = false, euroc = false, rosbag = false;
};

Layouts ParseLayouts(const std::string& format) {
  static const std::map<std::string, Layouts> kNames = {{"tum", {true, false, false}},
                                                        {"euroc", {false, true, false}},
                                                        {"rosbag", {false, false, true}},
                                                        {"both", {true, true, false}},
                                                        {"all", {true, true, true}}};
  Layouts l;
  std::stringstream list(format);
  for (std::string name; std::getline(list, name, ',');) {
    const auto it = kNames.find(name);
    if (it == kNames.end()) {
      throw slam::InputError(slam::InputLocation{"--format", 0, 0, ""},
                             "'" + name +
                                 "': expected tum, euroc, rosbag, both or all, "
                                 "or a comma list of them (tum,rosbag)");
    }
    l.tum |= it->second.tum;
    l.euroc |= it->second.euroc;
    l.rosbag |= it->second.rosbag;
  }
  if (!l.tum && !l.euroc && !l.rosbag) {
    throw slam::InputError(slam::InputLocation{"--format", 0, 0, ""}, "no layout given");
  }
  return l;
}

nlohmann::json Configuration(const RenderOptions& o, const sim::Scene& scene,
                             int frames) {
  nlohmann::json c;
  c["seed"] = o.sim.scene.seed;
  c["scene"] = o.sim.scene.scene;
  c["scene_name"] = scene.name;
  c["plan"] = o.sim.plan;
  c["lighting"] = o.sim.lighting;
  c["set"] = o.sim.scene.sets;
  c["size"] = o.sim.size;
  c["hfov_deg"] = o.sim.hfov_deg;
  c["samples_per_pixel"] = o.sim.samples_per_pixel;
  c["frames"] = frames;
  c["stride"] = o.stride;
  c["segmenter"] = o.sim.segmenter;
  c["survey_sigma_m"] = o.survey_sigma_m;
  c["imu_rate_hz"] = o.imu_rate_hz;
  c["imu_noise"] = o.imu_noise;
  c["gnss"] = o.sim.gnss;
  return c;
}

void Run(RenderOptions o) {
  CheckSets(o.sim.scene.sets, kFlightSetPrefixes);
  const Layouts layouts = ParseLayouts(o.format);
  if (o.imu_noise != "mems" && o.imu_noise != "none") {
    throw slam::InputError(slam::InputLocation{"--imu-noise", 0, 0, ""},
                           "'" + o.imu_noise + "': expected mems or none");
  }
  Simulation simulation(o.sim);
  o.sim = simulation.options();
  const slam::Camera& camera = simulation.camera();
  const int width = camera.width, height = camera.height;

  const int available = (simulation.FrameCount() + o.stride - 1) / o.stride;
  const int frames = o.frames > 0 ? std::min(o.frames, available) : available;
  sim::SequenceWriter::Options writer_options;
  writer_options.tum = layouts.tum;
  writer_options.euroc = layouts.euroc;
  writer_options.rosbag = layouts.rosbag;
  writer_options.clock_origin_ns = simulation.StartUtcNs();
  writer_options.fps = simulation.fps() / o.stride;
  writer_options.survey_sigma_m = o.survey_sigma_m;
  writer_options.seed = o.sim.scene.seed;
  sim::SequenceWriter writer({o.out, o.force, o.sim.InputPaths()}, writer_options,
                             camera);

  const Progress progress("render", "frame", frames, o.quiet);
  tbb::task_group writing;  // frame k is written while frame k + 1 renders
  sim::RenderedFrame frame[2];
  std::vector<cv::Mat> thumbs;
  for (int k = 0; k < frames; ++k) {
    // Frame k renders into one buffer while frame k - 1 is written from the other.
    sim::RenderedFrame& f = frame[k % 2];
    SimulatedFrame s = simulation.Render(k * o.stride, k, &f);
    writing.wait();
    writing.run(
        [&writer, &f, s] { writer.AddFrame(f, s.segmentation, s.truth, s.lighting); });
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
  if (frames > 0) {
    // The GNSS receiver records the flight from its start to the last frame
    // written.
    const sim::Trajectory& trajectory = simulation.trajectory();
    const double last_s =
        slam::NsToSeconds(trajectory.FrameTimestampNs((frames - 1) * o.stride));
    writer.SetGnss(simulation.GnssFixes(last_s), simulation.gnss_options());
    if (o.imu_rate_hz > 0) {
      sim::ImuOptions imu;
      imu.rate_hz = o.imu_rate_hz;
      if (o.imu_noise == "none") imu.noise = sim::ImuNoise::None();
      imu.seed = o.sim.scene.seed;
      // The IMU goes on to the next frame's time (within the flight): readers
      // that take the samples up to the next frame, as ORB-SLAM3's
      // mono_inertial_euroc does, find them for the last frame too.
      const double imu_until_s =
          std::min(trajectory.duration_s(), last_s + o.stride / simulation.fps());
      writer.SetImu(sim::SimulateImu([&](double t) { return trajectory.Evaluate(t); },
                                     imu_until_s, imu),
                    imu);
    }
  }
  const double render_s = progress.Seconds();
  if (!thumbs.empty()) {
    cv::Mat sheet;
    cv::hconcat(thumbs, sheet);
    slam::WriteImage(writer.staging() + "/contact_sheet.png", sheet);
  }
  writer.Commit(simulation.scene(),
                slam::JsonText(Configuration(o, simulation.scene(), frames), -1));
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
  o->sim.AddTo(cmd);
  cmd->add_option("--frames", o->frames, "render only the first K frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stride", o->stride, "keep every N-th camera frame (previews)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option(
         "--format", o->format,
         "layouts: tum, euroc, rosbag (a ROS 1 bag), both (tum,euroc), all, or a "
         "comma list")
      ->capture_default_str();
  cmd->add_option("--survey-sigma-m,--survey-sigma", o->survey_sigma_m,
                  "survey error per axis, metres")
      ->check(FiniteRange(0.0, 10.0, "m"))
      ->capture_default_str();
  cmd->add_option("--imu-rate-hz,--imu-rate", o->imu_rate_hz,
                  "IMU samples per second, EuRoC's mav0/imu0 (0: no IMU)")
      ->check(FiniteRange(0.0, 100000.0, "Hz"))
      ->capture_default_str();
  cmd->add_option("--imu-noise", o->imu_noise,
                  "mems (a consumer MEMS IMU's noise and bias walk) or none (exact)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--force", o->force, "replace an existing output folder");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
