// ptisim slam: PTI-SLAM on a sequence folder from disk (TUM monocular or
// EuRoC; ours or public). The SLAM sees images, timestamps, intrinsics, the
// stored segmentation masks and the survey; a ground truth in the folder
// (trajectory, objects.csv) is read by this tool for the report only.

#include <cstdio>
#include <filesystem>
#include <memory>

#include "sim/lighting/lighting_record.h"
#include "sim/sensors/gnss.h"
#include "slam/core/error.h"
#include "slam/core/gnss.h"
#include "slam/core/image_io.h"
#include "slam/core/json_text.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/core/text_file.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/lighting_analysis.h"
#include "tools/ptisim/progress.h"
#include "tools/ptisim/run_report.h"
#include "tools/ptisim/semantic_results.h"
#include "tools/ptisim/slam_results.h"
#include "tools/ptisim/slam_session.h"

namespace ptisim::tools {
namespace {

// The frame's image as SLAM reads it, of the camera's `shape`; a refusal
// names the index line listing the frame, then the image's own error.
cv::Mat ReadFrame(const slam::Sequence& sequence, const slam::SequenceFrame& frame,
                  const slam::ImageShape& shape) {
  try {
    return slam::ReadImage(frame.image_path, slam::ReadMode::kGray8, shape);
  } catch (const slam::InputError& e) {
    throw slam::InputError(
        slam::InputLocation{sequence.index_path, frame.index_line, 0, "frame"}, e.what());
  }
}

struct SlamCliOptions {
  std::string sequence;
  std::vector<std::string> sets;
  SlamCommandOptions slam;
};

void Run(const SlamCliOptions& o) {
  CheckSets(o.sets, kSlamSetPrefixes);
  const slam::SystemOptions options = o.slam.Load(o.sets);
  const slam::Sequence sequence = slam::OpenSequence(o.sequence);
  if (sequence.frames.empty()) {
    throw slam::InputError(slam::InputLocation{sequence.root, 0, 0, "frames"},
                           "the sequence has no frames");
  }
  std::optional<slam::Survey> survey;
  if (!sequence.survey_path.empty()) survey = slam::ReadSurvey(sequence.survey_path);
  // The drone's receiver: it may choose between association hypotheses (and
  // is scored as Table 2's GPS rows when there is a ground truth).
  std::vector<slam::GnssFix> fixes;
  if (!sequence.gnss_path.empty()) fixes = slam::ReadGnssCsv(sequence.gnss_path);
  std::shared_ptr<SequenceMaskSegmenter> segmenter;
  const bool has_masks = std::any_of(
      sequence.frames.begin(), sequence.frames.end(),
      [](const slam::SequenceFrame& f) { return !f.segmentation_path.empty(); });
  if (has_masks) segmenter = std::make_shared<SequenceMaskSegmenter>(sequence);
  // Evaluation only: the truth never reaches the SLAM.
  SemanticTruth truth;
  truth.poses = slam::ReadSequenceGroundTruth(sequence);
  const std::string objects_path = sequence.root + "/objects.csv";
  if (std::filesystem::exists(objects_path)) {
    truth.insulators = slam::ParseTruthObjects(slam::ReadTextFile(objects_path),
                                               objects_path, "insulator");
  }
  // PTI-Sim's lighting.csv, for the ATE plot's lighting events and the light
  // that broke a failed run.
  std::vector<sim::LightingRecord> light;
  const std::string lighting_path = sequence.root + "/lighting.csv";
  if (std::filesystem::exists(lighting_path))
    light = sim::ParseLightingCsv(slam::ReadTextFile(lighting_path), lighting_path);
  const auto vocabulary = LoadVocabulary(o.slam.vocabulary);
  slam::StagedOutputDir out(o.slam.Output({o.sequence}));

  slam::System system(sequence.camera, options, vocabulary, segmenter, survey);
  CameraClock clock(options.mode, sequence.fps);
  GnssFeed gnss_feed(fixes);
  const size_t count = o.slam.frames > 0
                           ? std::min<size_t>(o.slam.frames, sequence.frames.size())
                           : sequence.frames.size();
  // Every frame must be the camera's size in 8 bits: checked from the header,
  // before a wrong or huge image is decoded.
  const slam::ImageShape shape{sequence.camera.width, sequence.camera.height, CV_8U};
  const Progress progress("slam", "frame", static_cast<long>(count), o.slam.quiet);
  for (size_t k = 0; k < count; ++k) {
    progress.Update(static_cast<long>(k + 1));
    const slam::SequenceFrame& frame = sequence.frames[k];
    const cv::Mat gray = ReadFrame(sequence, frame, shape);
    if (!clock.Admit(frame.t_ns)) continue;
    gnss_feed.Until(frame.t_ns, &system);
    const slam::Stopwatch track_clock;
    system.Track(gray, frame.t_ns);
    clock.Tracked(track_clock.ElapsedMs());
  }
  progress.Finish();
  system.Finish();
  if (segmenter != nullptr) segmenter->ThrowIfFailed();
  nlohmann::json config{{"sequence", o.sequence},
                        {"config", o.slam.config},
                        {"set", o.sets},
                        {"mode", slam::PipelineModeName(options.mode)},
                        {"frames", static_cast<int>(count)}};
  nlohmann::json report = WriteSlamResults(system, out.staging(), truth.poses, config);
  report["tracking"]["dropped_frames"] = clock.dropped();
  std::string gnss_table;
  if (!fixes.empty() && !truth.poses.empty()) {
    // gnss.csv's antenna is PTI-Sim's, above the camera (docs/formats.md).
    report["gnss"] = ScoreGnss(fixes, sim::AntennaLeverArm(sim::GnssOptions()),
                               truth.poses, &gnss_table);
  }
  if (!truth.poses.empty()) {
    const slam::AteResult ate =
        slam::ComputeAte(system.FrameTrajectory(), truth.poses, slam::Alignment::kSim3);
    if (ate.ok()) truth.truth_from_slam = ate.truth_from_estimate;
  }
  // Without the rendered instance layers, every insulator counts as visible.
  for (const slam::TruthObject& t : truth.insulators) truth.visible.insert(t.instance);
  const bool evaluate = !truth.poses.empty() && !truth.insulators.empty();
  WriteSemanticResults(system, out.staging(), survey, evaluate ? &truth : nullptr,
                       &report);
  AddFailureLight(light, &report);  // which light broke a failed run
  slam::WriteTextFile(out.Path("report.json"), slam::JsonText(report));
  WriteRunReport(out.staging(), report, PlotInputs(system, truth, std::move(light)));
  out.Commit();
  PrintSlamSummary(report, report.value("ate_table", ""));
  std::printf("%s", gnss_table.c_str());
  std::printf("%s", FormatSemanticTables(report).c_str());
  std::printf("wrote %s\n", o.slam.out.c_str());
}

}  // namespace

void AddSlamCommand(CLI::App* app) {
  auto o = std::make_shared<SlamCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "slam", "Run PTI-SLAM on a TUM monocular or EuRoC sequence folder from disk");
  cmd->add_option("--sequence", o->sequence, "sequence folder (rgb.txt or mav0/)")
      ->required();
  cmd->add_option("--set", o->sets, "override a setting: slam.KEY=VALUE (repeatable)");
  o->slam.AddTo(cmd);
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
