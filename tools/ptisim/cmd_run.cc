// ptisim run: render a flight, run PTI-SLAM on the frames in the same
// process (the simulated segmentation network feeding its semantic threads,
// the scene's survey its geo-positioning) and score it against the exact
// ground truth.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "sim/dataset/objects_csv.h"
#include "slam/core/json_text.h"
#include "slam/core/output_dir.h"
#include "slam/core/text_file.h"
#include "slam/eval/report.h"
#include "slam/eval/trajectory_error.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/lighting_analysis.h"
#include "tools/ptisim/progress.h"
#include "tools/ptisim/run_report.h"
#include "tools/ptisim/semantic_results.h"
#include "tools/ptisim/simulation.h"
#include "tools/ptisim/slam_results.h"
#include "tools/ptisim/slam_session.h"

namespace ptisim::tools {
namespace {

// Survey error of the surveyed insulator positions handed to the SLAM, m
// (the paper's RTK ground truth: under 2 cm).
constexpr double kSurveySigmaM = 0.02;

struct RunCliOptions {
  SimulationOptions sim;
  SlamCommandOptions slam;
  bool bench = false;           // ptisim bench: also the Table 8 layout
  bool render_in_turn = false;  // render each frame in the SLAM's thread
};

// Peak resident memory of this process so far, MiB.
double PeakRssMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

// `ptisim bench`'s table: per module the median, min and max per call, and
// its total against the run's wall time, beside the paper's Table 8.
std::string FormatBenchTable(const nlohmann::json& report, double flight_s) {
  const nlohmann::json& t = report["timing"];
  const double wall_s = t.value("wall_s", 0.0);
  std::string text =
      "Table 8 layout (ms per call; total s and its share of the run's wall time; "
      "threads overlap, so shares need not add up)\n"
      "  module                     calls   median      min      max   total s  share  "
      "paper\n";
  const auto row = [&](const char* name, const nlohmann::json& j, const char* paper) {
    const bool has = j.is_object() && j.contains("count") && j.value("count", 0) > 0;
    const double count = has ? j["count"].get<double>() : 0.0;
    const auto field = [&](const char* plain, const char* with_unit) {
      return j.contains(plain) ? j[plain].get<double>() : j.value(with_unit, 0.0);
    };
    const double total_s = has ? field("mean", "mean_ms") * count / 1000.0 : 0.0;
    char line[200];
    if (!has) {
      std::snprintf(line, sizeof(line), "  %-24s %7s %8s %8s %8s %9s %6s  %s\n", name,
                    "-", "-", "-", "-", "-", "-", paper);
    } else {
      std::snprintf(line, sizeof(line),
                    "  %-24s %7.0f %8.1f %8.1f %8.1f %9.1f %5.0f%%  %s\n", name, count,
                    field("median", "median_ms"), field("min", "min_ms"),
                    field("max", "max_ms"), total_s,
                    100.0 * total_s / std::max(wall_s, 1e-9), paper);
    }
    text += line;
  };
  const bool in_turn = report["configuration"].value("render_in_turn", false);
  row(in_turn ? "rendering" : "rendering (own thread)",
      t.value("render_ms", nlohmann::json()), "-");
  row("tracking", t.value("track_ms", nlohmann::json()), "81");
  row("  of it ORB extraction", t.value("extract_ms", nlohmann::json()), "-");
  row("local mapping (thread)", t.value("mapping_ms", nlohmann::json()), "-");
  row("loop closing (thread)", t.value("loop_ms", nlohmann::json()), "-");
  row("segmentation (thread)", t.value("segmentation_ms", nlohmann::json()), "291");
  row("semantic batch (thread)", t.value("semantic_batch_ms", nlohmann::json()), "703");
  const nlohmann::json& render = t.value("render_ms", nlohmann::json::object());
  const double render_fps = 1000.0 / std::max(render.value("median", 0.0), 1e-9);
  text += "whole run: " + Fmt("%.1f", wall_s) + " s wall for " + Fmt("%.1f", flight_s) +
          " s of flight, real-time factor " +
          Fmt("%.2f", flight_s / std::max(wall_s, 1e-9)) +
          " (goal: 60 s of flight in <= 60 s); rendering " + Fmt("%.1f", render_fps) +
          " frames/s (median); peak memory " + Fmt("%.0f", t.value("peak_rss_mib", 0.0)) +
          " MiB\n";
  return text;
}

// What the flight gave besides the system's own state.
struct FlownRun {
  std::vector<sim::LightingRecord> light;  // per frame
  std::vector<double> render_frame_ms;
  double wall_s = 0.0;
};

// Renders `frames` frames (ahead on a thread, unless `render_in_turn`) and
// gives the system each admitted frame with its mask and the fixes before
// it; the truth and visibility record every frame.
FlownRun FlyAndTrack(Simulation* simulation, int frames, bool render_in_turn,
                     const std::vector<slam::GnssFix>& fixes,
                     HandedMaskSegmenter* segmenter, CameraClock* clock,
                     InsulatorVisibility* visibility, SemanticTruth* truth,
                     slam::System* system, const Progress& progress) {
  FlownRun flown;
  GnssFeed gnss_feed(fixes);
  const auto start = std::chrono::steady_clock::now();
  RenderAhead rendering(simulation, frames, 1,
                        render_in_turn ? 0 : RenderAhead::kDefaultDepth);
  while (std::optional<RenderAhead::Item> item = rendering.Next()) {
    const SimulatedFrame& s = item->simulated;
    const sim::RenderedFrame& frame = item->frame;
    flown.render_frame_ms.push_back(item->render_ms);
    progress.Update(static_cast<long>(flown.render_frame_ms.size()));
    truth->poses.push_back({s.poses.t_ns, s.poses.world_from_cam});
    flown.light.push_back(s.lighting);
    visibility->Add(frame.instance);
    if (!clock->Admit(s.poses.t_ns)) continue;
    // The grey image a sequence on disk would give (RGB PNG read as Rec.601
    // luma), so `render` + `slam` and `run` see the same pixels.
    cv::Mat gray;
    cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
    segmenter->Offer(s.poses.t_ns, s.segmentation);
    gnss_feed.Until(s.poses.t_ns, system);
    const slam::Stopwatch track_clock;
    system->Track(gray, s.poses.t_ns);
    clock->Tracked(track_clock.ElapsedMs());
  }
  progress.Finish();
  system->Finish();
  flown.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return flown;
}

// report.json's `configuration`: what the run was asked for.
nlohmann::json RunConfiguration(const RunCliOptions& o, const Simulation& simulation,
                                const slam::SystemOptions& options, int frames) {
  return {{"scene", simulation.options().scene.scene},
          {"plan", o.sim.plan},
          {"lighting", o.sim.lighting},
          {"seed", o.sim.scene.seed},
          {"set", o.sim.scene.sets},
          {"size", o.sim.size},
          {"segmenter", o.sim.segmenter},
          {"gnss", o.sim.gnss},
          {"config", o.slam.config},
          {"mode", slam::PipelineModeName(options.mode)},
          {"frames", frames},
          {"render_in_turn", o.render_in_turn}};
}

void Run(RunCliOptions o) {
  CheckSets(o.sim.scene.sets, kRunSetPrefixes);
  slam::SystemOptions options = o.slam.Load(o.sim.scene.sets);
  options.tracker.keyframe_max_frames = std::max(1, options.tracker.keyframe_max_frames);
  Simulation simulation(o.sim);
  const auto vocabulary = LoadVocabulary(o.slam.vocabulary);
  slam::StagedOutputDir out(o.slam.Output(simulation.options().InputPaths()));

  // What the UAV is given: images, intrinsics, the network's masks and the
  // surveyed insulator positions. The exact objects are for scoring only.
  const std::string survey_csv =
      sim::SurveyCsv(simulation.scene(), kSurveySigmaM, o.sim.scene.seed);
  slam::WriteTextFile(out.Path("survey.csv"), survey_csv);
  std::optional<slam::Survey> survey = slam::ParseSurvey(survey_csv, "survey.csv");
  const std::string objects_csv = sim::ObjectsCsv(simulation.scene());
  slam::WriteTextFile(out.Path("objects_truth.csv"), objects_csv);
  SemanticTruth truth;
  truth.insulators = slam::ParseTruthObjects(objects_csv, "objects.csv", "insulator");
  InsulatorVisibility visibility(truth.insulators, options.semantic.roi);

  auto segmenter = std::make_shared<HandedMaskSegmenter>();
  slam::System system(simulation.camera(), options, vocabulary, segmenter, survey);
  CameraClock clock(options.mode, simulation.fps());
  const int frames = o.slam.frames > 0 ? std::min(o.slam.frames, simulation.FrameCount())
                                       : simulation.FrameCount();
  // The drone's receiver from the start of the flight to the last frame: the
  // SLAM gets each fix before the frames after it (GnssFeed).
  const std::vector<slam::GnssFix> fixes =
      frames > 0 ? simulation.GnssFixes(slam::NsToSeconds(
                       simulation.trajectory().FrameTimestampNs(frames - 1)))
                 : std::vector<slam::GnssFix>();
  FlownRun flown =
      FlyAndTrack(&simulation, frames, o.render_in_turn, fixes, segmenter.get(), &clock,
                  &visibility, &truth, &system,
                  Progress(o.bench ? "bench" : "run", "frame", frames, o.slam.quiet));
  slam::WriteTumTrajectory(out.Path("groundtruth.txt"), truth.poses);
  const nlohmann::json config = RunConfiguration(o, simulation, options, frames);
  nlohmann::json report = WriteSlamResults(system, out.staging(), truth.poses, config);
  std::string gnss_table;
  if (simulation.gnss_options().profile.enabled() && !truth.poses.empty()) {
    slam::WriteTextFile(out.Path("gnss.csv"), slam::GnssCsv(fixes));
    report["gnss"] = ScoreGnss(fixes, sim::AntennaLeverArm(simulation.gnss_options()),
                               truth.poses, &gnss_table);
    report["gnss"]["profile"] = simulation.gnss_options().profile.name;
    report["gnss"]["rate_hz"] = simulation.gnss_options().rate_hz;
  }
  report["tracking"]["dropped_frames"] = clock.dropped();
  const slam::AteResult ate =
      slam::ComputeAte(system.FrameTrajectory(), truth.poses, slam::Alignment::kSim3);
  if (ate.ok()) truth.truth_from_slam = ate.truth_from_estimate;
  // Seen whole in at least a second of flight.
  truth.visible = visibility.Visible(static_cast<int>(simulation.fps()));
  WriteSemanticResults(system, out.staging(), survey, &truth, &report);
  slam::WriteTextFile(out.Path("lighting.csv"), sim::LightingCsv(flown.light));
  AddFailureLight(flown.light, &report);  // which light broke a failed run
  const double render_ms_mean = slam::Summarize(flown.render_frame_ms).mean;
  report["timing"]["render_ms_mean"] = render_ms_mean;
  report["timing"]["wall_s"] = flown.wall_s;
  report["timing"]["render_ms"] = TimingJson(flown.render_frame_ms);
  report["timing"]["peak_rss_mib"] = PeakRssMib();
  slam::WriteTextFile(out.Path("report.json"), slam::JsonText(report));
  WriteRunReport(out.staging(), report,
                 PlotInputs(system, truth, std::move(flown.light)));
  out.Commit();
  PrintSlamSummary(report, report.value("ate_table", ""));
  std::printf("%s", gnss_table.c_str());
  std::printf("%s", FormatSemanticTables(report).c_str());
  if (o.bench)
    std::printf("%s", FormatBenchTable(report, frames / simulation.fps()).c_str());
  std::printf("wrote %s: %d frames in %.1f s (rendering %.1f ms/frame)\n",
              o.slam.out.c_str(), frames, flown.wall_s, render_ms_mean);
}

}  // namespace

void AddRunOptions(CLI::App* cmd, RunCliOptions* o) {
  o->sim.AddTo(cmd);
  o->slam.AddTo(cmd);
  AddRenderInTurnFlag(cmd, &o->render_in_turn);
}

void AddRunCommand(CLI::App* app) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "run", "Render a flight, run PTI-SLAM on it in the same process and evaluate it");
  AddRunOptions(cmd, o.get());
  cmd->callback([o] { Run(*o); });
}

void CheckRunArguments(const std::vector<std::string>& args) {
  CLI::App cmd;
  RunCliOptions o;
  AddRunOptions(&cmd, &o);
  std::vector<std::string> reversed = args;  // CLI11 takes the words last first
  reversed.insert(reversed.end(), {"--out", "unused"});
  std::reverse(reversed.begin(), reversed.end());
  try {
    cmd.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw slam::InputError(e.what());
  }
  CheckSets(o.sim.scene.sets, kRunSetPrefixes);
  o.slam.Load(o.sim.scene.sets);
  LoadSimulationInputs(o.sim);
}

void AddBenchCommand(CLI::App* app) {
  auto o = std::make_shared<RunCliOptions>();
  o->bench = true;
  CLI::App* cmd = app->add_subcommand(
      "bench",
      "ptisim run, then the Table 8 layout: ms per module (median, min, max), the share "
      "of "
      "each in the wall time, rendering frames/s, the real-time factor and peak memory");
  AddRunOptions(cmd, o.get());
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
