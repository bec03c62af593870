// PTI-SLAM end to end with its semantic threads on a short rendered orbit of
// the default scene: the simulated segmentation network feeds the
// segmentation thread, the scene's survey the geo-positioning. Every
// insulator the flight shows must be mapped exactly once (no duplicates, no
// ghosts), close to its true position; the automatic association with the
// survey must be right; and a lockstep rerun must give the same objects.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sim/dataset/objects_csv.h"
#include "slam/eval/trajectory_error.h"
#include "slam/pipeline/system.h"
#include "tools/ptisim/semantic_results.h"
#include "tools/ptisim/simulation.h"
#include "tools/ptisim/slam_results.h"
#include "tools/ptisim/slam_session.h"

namespace ptisim::slam {
namespace {

struct RenderedFlight {
  Camera camera;
  double fps = 20.0;
  std::vector<cv::Mat> gray, masks;
  tools::SemanticTruth truth;
  std::string survey_csv;
};

const RenderedFlight& Flight() {
  static const RenderedFlight flight = [] {
    tools::SimulationOptions o;
    o.scene.scene = "scenes/miniature_t_tower.yaml";
    // Two thirds of the default orbit's duration, one lap and a quarter: the
    // end revisits the start.
    o.scene.sets = {"plan.duration_s=40", "plan.laps=1.25", "plan.ramp_s=1"};
    tools::Simulation simulation(o);
    RenderedFlight f;
    f.camera = simulation.camera();
    f.fps = simulation.fps();
    f.survey_csv = sim::SurveyCsv(simulation.scene(), 0.02, o.scene.seed);
    f.truth.insulators = ParseTruthObjects(sim::ObjectsCsv(simulation.scene()),
                                           "objects.csv", "insulator");
    tools::InsulatorVisibility visibility(f.truth.insulators, slam::GridRoiOptions{});
    sim::RenderedFrame frame;
    for (int k = 0; k < simulation.FrameCount(); ++k) {
      const tools::SimulatedFrame s = simulation.Render(k, k, &frame);
      cv::Mat gray;
      cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
      f.gray.push_back(gray);
      f.masks.push_back(s.segmentation.clone());
      f.truth.poses.push_back({s.poses.t_ns, s.poses.world_from_cam});
      visibility.Add(frame.instance);
    }
    f.truth.visible = visibility.Visible(static_cast<int>(f.fps));
    return f;
  }();
  return flight;
}

std::unique_ptr<System> RunSlam(const RenderedFlight& f, size_t frames) {
  auto segmenter = std::make_shared<tools::HandedMaskSegmenter>();
  auto system =
      std::make_unique<System>(f.camera, SystemOptions{}, tools::LoadVocabulary(""),
                               segmenter, ParseSurvey(f.survey_csv, "survey.csv"));
  for (size_t k = 0; k < std::min(frames, f.gray.size()); ++k) {
    segmenter->Offer(f.truth.poses[k].t_ns, f.masks[k]);
    system->Track(f.gray[k], f.truth.poses[k].t_ns);
  }
  system->Finish();
  return system;
}

TEST(SemanticSystem, MapsEveryVisibleInsulatorOnceAndPlacesTheUav) {
  const RenderedFlight& f = Flight();
  ASSERT_GE(f.truth.visible.size(), 5u);
  const std::unique_ptr<System> system = RunSlam(f, f.gray.size());
  tools::SemanticTruth truth = f.truth;
  const AteResult ate =
      ComputeAte(system->FrameTrajectory(), truth.poses, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  truth.truth_from_slam = ate.truth_from_estimate;
  const nlohmann::json report =
      tools::SemanticReport(*system, ParseSurvey(f.survey_csv, "survey.csv"), &truth);
  const nlohmann::json& objects = report["objects"];
  std::printf(
      "objects %d, mapped %d of %d visible, duplicates %d, ghosts %d, RMSE %.4f m; "
      "association %s; geo RMSE %.4f m max %.4f m\n",
      objects.value("count", 0), objects.value("mapped_visible", 0),
      static_cast<int>(f.truth.visible.size()), objects.value("duplicates", 0),
      objects.value("ghosts", 0), objects.value("rmse_m", -1.0),
      report["geo"].value("association_reason", std::string("right")).c_str(),
      report["geo"].value("rmse_m", -1.0), report["geo"].value("max_m", -1.0));
  EXPECT_EQ(objects["mapped_visible"].get<int>(),
            static_cast<int>(f.truth.visible.size()));
  EXPECT_EQ(objects["duplicates"].get<int>(), 0);
  EXPECT_EQ(objects["ghosts"].get<int>(), 0);
  // Every mapped object counted (the error statistics' own count once
  // replaced it), each scored once: no duplicate, no ghost.
  EXPECT_EQ(objects["count"].get<int>(), objects["mapped_visible"].get<int>());
  EXPECT_EQ(objects["scored"].get<int>(), objects["mapped_visible"].get<int>());
  ASSERT_TRUE(objects.contains("rmse_m"));
  EXPECT_LT(objects["rmse_m"].get<double>(), 0.10);
  EXPECT_TRUE(report["geo"]["association_correct"].get<bool>());
  ASSERT_TRUE(report["geo"].contains("rmse_m"));
  EXPECT_LT(report["geo"]["rmse_m"].get<double>(), 0.30);
}

TEST(SemanticSystem, LockstepRerunGivesTheSameObjects) {
  const RenderedFlight& f = Flight();
  // A third of the flight: enough for confirmed objects.
  const SemanticSnapshot a = RunSlam(f, 300)->Semantic();
  const SemanticSnapshot b = RunSlam(f, 300)->Semantic();
  ASSERT_EQ(a.objects.size(), b.objects.size());
  ASSERT_GT(a.objects.size(), 0u);
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].object.centroid_world, b.objects[i].object.centroid_world)
        << i;
    EXPECT_EQ(a.objects[i].object.weight, b.objects[i].object.weight) << i;
  }
  ASSERT_EQ(a.batches.size(), b.batches.size());
}

}  // namespace
}  // namespace ptisim::slam
