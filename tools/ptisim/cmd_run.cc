// ptisim run: render a flight, run PTI-SLAM on the frames in the same
// process (the simulated segmentation network feeding its semantic threads,
// the scene's survey its geo-positioning) and score it against the exact
// ground truth.

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "sim/dataset/objects_csv.h"
#include "slam/core/output_dir.h"
#include "slam/core/text_file.h"
#include "tools/ptisim/common.h"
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
};

void Run(RunCliOptions o) {
  slam::SystemOptions options = o.slam.Load(o.sim.scene.sets);
  options.tracker.keyframe_max_frames = std::max(1, options.tracker.keyframe_max_frames);
  Simulation simulation(o.sim);
  const auto vocabulary = LoadVocabulary(o.slam.vocabulary);
  slam::StagedOutputDir out(o.slam.out, o.slam.force);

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
  InsulatorVisibility visibility(truth.insulators);

  auto segmenter = std::make_shared<HandedMaskSegmenter>();
  slam::System system(simulation.camera(), options, vocabulary, segmenter, survey);
  CameraClock clock(options.mode, simulation.fps());
  const int frames = o.slam.frames > 0 ? std::min(o.slam.frames, simulation.FrameCount())
                                       : simulation.FrameCount();
  sim::RenderedFrame frame;
  std::vector<LightSample> light;
  double render_ms = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    const slam::Stopwatch render_clock;
    const SimulatedFrame s = simulation.Render(k, k, &frame);
    render_ms += render_clock.ElapsedMs();
    truth.poses.push_back({s.poses.t_ns, s.poses.world_from_cam});
    light.push_back({s.lighting.t_s, s.lighting.sun_luminance, s.lighting.cloud_coverage,
                     s.lighting.sun_angle_deg});
    visibility.Add(frame.instance);
    if (!clock.Admit(s.poses.t_ns)) continue;
    // The grey image a sequence on disk would give (RGB PNG read as Rec.601
    // luma), so `render` + `slam` and `run` see the same pixels.
    cv::Mat gray;
    cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
    segmenter->Offer(s.poses.t_ns, s.segmentation);
    const slam::Stopwatch track_clock;
    system.Track(gray, s.poses.t_ns);
    clock.Tracked(track_clock.ElapsedMs());
  }
  system.Finish();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  slam::WriteTumTrajectory(out.Path("groundtruth.txt"), truth.poses);
  nlohmann::json config{{"scene", simulation.options().scene.scene},
                        {"plan", o.sim.plan},
                        {"lighting", o.sim.lighting},
                        {"seed", o.sim.scene.seed},
                        {"set", o.sim.scene.sets},
                        {"size", o.sim.size},
                        {"segmenter", o.sim.segmenter},
                        {"config", o.slam.config},
                        {"mode", slam::PipelineModeName(options.mode)},
                        {"frames", frames}};
  nlohmann::json report = WriteSlamResults(system, out.staging(), truth.poses, config);
  report["tracking"]["dropped_frames"] = clock.dropped();
  const slam::AteResult ate =
      slam::ComputeAte(system.FrameTrajectory(), truth.poses, slam::Alignment::kSim3);
  if (ate.ok()) truth.truth_from_slam = ate.truth_from_estimate;
  // Seen whole in at least a second of flight.
  truth.visible = visibility.Visible(static_cast<int>(simulation.fps()));
  WriteSemanticResults(system, out.staging(), survey, &truth, &report);
  report["timing"]["render_ms_mean"] = render_ms / std::max(frames, 1);
  report["timing"]["wall_s"] = wall_s;
  slam::WriteTextFile(out.Path("report.json"), report.dump(2) + "\n");
  RunPlotInputs plots{
      truth.poses, system.FrameTrajectory(), truth.truth_from_slam, truth.insulators,
      {},          std::move(light)};
  if (system.semantic_enabled()) {
    for (const slam::ObjectSnapshot& o : system.Semantic().objects)
      plots.objects_slam.push_back(o.object.centroid_world);
  }
  WriteRunReport(out.staging(), report, plots);
  out.Commit();
  PrintSlamSummary(report, report.value("ate_table", ""));
  std::printf("%s", FormatSemanticTables(report).c_str());
  std::printf("wrote %s: %d frames in %.1f s (rendering %.1f ms/frame)\n",
              o.slam.out.c_str(), frames, wall_s, render_ms / std::max(frames, 1));
}

}  // namespace

void AddRunCommand(CLI::App* app) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app->add_subcommand(
      "run", "Render a flight, run PTI-SLAM on it in the same process and evaluate it");
  o->sim.AddTo(cmd);
  o->slam.AddTo(cmd);
  cmd->callback([o] { Run(*o); });
}

}  // namespace ptisim::tools
