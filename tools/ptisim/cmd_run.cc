// ptisim run: render a flight, run PTI-SLAM on the frames in the same
// process and score it against the exact ground truth.

#include <chrono>
#include <cstdio>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "slam/core/output_dir.h"
#include "slam/core/text_file.h"
#include "slam/pipeline/system_options_io.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/simulation.h"
#include "tools/ptisim/slam_results.h"

namespace ptisim::tools {
namespace {

struct RunCliOptions {
  SimulationOptions sim;
  std::string config;
  std::string vocabulary;
  std::string mode;
  int frames = 0;
  std::string out;
  bool force = false;
};

void Run(RunCliOptions o) {
  const std::vector<slam::YamlOverride> overrides = ParseOverrides(o.sim.scene.sets);
  slam::SystemOptions options = slam::LoadSystemOptions(
      o.config.empty() ? "" : ResolveDataPath(o.config), overrides);
  if (!o.mode.empty()) options.mode = slam::ParsePipelineMode(o.mode);
  options.tracker.keyframe_max_frames = std::max(1, options.tracker.keyframe_max_frames);
  Simulation simulation(o.sim);
  const auto vocabulary = LoadVocabulary(o.vocabulary);
  slam::StagedOutputDir out(o.out, o.force);

  slam::System system(simulation.camera(), options, vocabulary);
  const int frames = o.frames > 0 ? std::min(o.frames, simulation.FrameCount())
                                  : simulation.FrameCount();
  std::vector<slam::StampedPose> truth;
  sim::RenderedFrame frame;
  double render_ms = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const SimulatedFrame s = simulation.Render(k, k, &frame);
    render_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
            .count();
    truth.push_back({s.poses.t_ns, s.poses.world_from_cam});
    // The grey image a sequence on disk would give (RGB PNG read as Rec.601
    // luma), so `render` + `slam` and `run` see the same pixels.
    cv::Mat gray;
    cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
    system.Track(gray, s.poses.t_ns);
  }
  system.Finish();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  slam::WriteTumTrajectory(out.Path("groundtruth.txt"), truth);
  nlohmann::json config{{"scene", simulation.options().scene.scene},
                        {"plan", o.sim.plan},
                        {"lighting", o.sim.lighting},
                        {"seed", o.sim.scene.seed},
                        {"set", o.sim.scene.sets},
                        {"size", o.sim.size},
                        {"config", o.config},
                        {"mode", slam::PipelineModeName(options.mode)},
                        {"frames", frames}};
  nlohmann::json report = WriteSlamResults(system, out.staging(), truth, config);
  report["timing"]["render_ms_mean"] = render_ms / std::max(frames, 1);
  report["timing"]["wall_s"] = wall_s;
  slam::WriteTextFile(out.Path("report.json"), report.dump(2) + "\n");
  out.Commit();
  PrintSlamSummary(report, report.value("ate_table", ""));
  std::printf("wrote %s: %d frames in %.1f s (rendering %.1f ms/frame)\n", o.out.c_str(),
              frames, wall_s, render_ms / std::max(frames, 1));
}

}  // namespace

void AddRunCommand(CLI::App* app) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "run", "Render a flight, run PTI-SLAM on it in the same process and evaluate it");
  o->sim.AddTo(cmd);
  cmd->add_option("--config", o->config,
                  "SLAM settings YAML (default: built-in, as scenes/slam/pti_slam.yaml)");
  cmd->add_option("--mode", o->mode, "lockstep (deterministic) or realtime");
  cmd->add_option("--vocabulary", o->vocabulary,
                  "vocabulary file (default: the shipped one)");
  cmd->add_option("--frames", o->frames, "only the first K frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--force", o->force, "replace an existing output folder");
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
