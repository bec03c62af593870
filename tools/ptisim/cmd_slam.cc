// ptisim slam: PTI-SLAM on a sequence folder from disk (TUM monocular or
// EuRoC; ours or public). The SLAM sees images, timestamps and intrinsics
// only; a ground truth in the folder is read by this tool for the report.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/eval/report.h"
#include "slam/pipeline/system_options_io.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/slam_results.h"

namespace ptisim::tools {
namespace {

struct SlamCliOptions {
  std::string sequence;
  std::string config;
  std::string vocabulary;
  std::string mode;
  std::vector<std::string> sets;
  int frames = 0;
  std::string out;
  bool force = false;
};

void Run(const SlamCliOptions& o) {
  const std::vector<slam::YamlOverride> overrides = ParseOverrides(o.sets);
  slam::SystemOptions options = slam::LoadSystemOptions(
      o.config.empty() ? "" : ResolveDataPath(o.config), overrides);
  if (!o.mode.empty()) options.mode = slam::ParsePipelineMode(o.mode);
  const slam::Sequence sequence = slam::OpenSequence(o.sequence);
  if (sequence.frames.empty()) {
    throw slam::InputError(slam::InputLocation{sequence.root, 0, 0, "frames"},
                           "the sequence has no frames");
  }
  // Evaluation only: the truth never reaches the SLAM.
  std::vector<slam::StampedPose> truth;
  if (!sequence.groundtruth_path.empty() && sequence.layout == "tum") {
    truth = slam::ReadTumTrajectory(sequence.groundtruth_path);
  }
  const auto vocabulary = LoadVocabulary(o.vocabulary);
  slam::StagedOutputDir out(o.out, o.force);

  slam::System system(sequence.camera, options, vocabulary);
  const size_t count = o.frames > 0 ? std::min<size_t>(o.frames, sequence.frames.size())
                                    : sequence.frames.size();
  int dropped = 0;
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = 0; k < count; ++k) {
    const slam::SequenceFrame& frame = sequence.frames[k];
    if (options.mode == slam::PipelineMode::kRealtime) {
      // Frames arrive on the camera clock; one that is already a frame
      // period late when tracking is free again is dropped.
      const auto due =
          start + std::chrono::nanoseconds(frame.t_ns - sequence.frames[0].t_ns);
      const auto period = std::chrono::nanoseconds(
          static_cast<int64_t>(1e9 / std::max(sequence.fps, 1.0)));
      if (std::chrono::steady_clock::now() > due + period) {
        ++dropped;
        continue;
      }
      std::this_thread::sleep_until(due);
    }
    const cv::Mat gray = slam::ReadImage(frame.image_path, slam::ReadMode::kGray8);
    system.Track(gray, frame.t_ns);
  }
  system.Finish();
  nlohmann::json config{{"sequence", o.sequence},
                        {"config", o.config},
                        {"set", o.sets},
                        {"mode", slam::PipelineModeName(options.mode)},
                        {"frames", static_cast<int>(count)}};
  nlohmann::json report = WriteSlamResults(system, out.staging(), truth, config);
  report["tracking"]["dropped_frames"] = dropped;
  out.Commit();
  PrintSlamSummary(report, report.value("ate_table", ""));
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void AddSlamCommand(CLI::App* app) {
  auto o = std::make_shared<SlamCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "slam", "Run PTI-SLAM on a TUM monocular or EuRoC sequence folder from disk");
  cmd->add_option("--sequence", o->sequence, "sequence folder (rgb.txt or mav0/)")
      ->required();
  cmd->add_option("--config", o->config,
                  "SLAM settings YAML (default: built-in, as scenes/slam/pti_slam.yaml)");
  cmd->add_option("--set", o->sets, "override a setting: slam.KEY=VALUE (repeatable)");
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
