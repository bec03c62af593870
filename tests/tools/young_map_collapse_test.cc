// A young map shrinking into the zero-baseline solution is started over
// (Tracker::Options::collapse_depth_ratio), on the case that showed it: seed
// 4 of the default orbit initialises from a poor two-view solution whose
// estimated path per true metre then shrinks many-fold within a second,
// while the UAV keeps its distance to the tower. The poor solution is a
// matter of RANSAC draws too: with the two-view seed 1 (the default, as in
// the built-in YAML) it collapses, with seed 0 it does not. If rendering or
// initialisation changes and seed 4 no longer collapses, the first test says
// so; pick another seed whose `ptisim run --seed S --set
// slam.tracking.collapse_depth_ratio=0` path shrinks within a second.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "slam/pipeline/system.h"
#include "slam/pipeline/system_options_io.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/simulation.h"
#include "tools/ptisim/slam_results.h"

namespace ptisim::tools {
namespace {

constexpr int kFrames = 140;  // 7 s: initialisation at about 4.2 s

struct Flight {
  std::vector<cv::Mat> gray;
  std::vector<slam::StampedPose> truth;
  slam::Camera camera;
};

const Flight& SeedFour() {
  static const Flight flight = [] {
    SimulationOptions o;
    o.scene.scene = DefaultScenePath();
    o.scene.seed = 4;
    Simulation simulation(o);
    Flight f;
    f.camera = simulation.camera();
    RenderAhead rendering(&simulation, kFrames);
    while (std::optional<RenderAhead::Item> item = rendering.Next()) {
      cv::Mat gray;
      cv::cvtColor(item->frame.rgb, gray, cv::COLOR_RGB2GRAY);
      f.gray.push_back(gray);
      f.truth.push_back(
          {item->simulated.poses.t_ns, item->simulated.poses.world_from_cam});
    }
    return f;
  }();
  return flight;
}

struct SlamRun {
  int resets = 0;
  std::vector<slam::StampedPose> trajectory;  // the last map's frames
};

SlamRun Fly(double collapse_depth_ratio) {
  const Flight& flight = SeedFour();
  // `ptisim run`'s settings (the built-in YAML), without the semantic threads.
  slam::SystemOptions options = slam::LoadSystemOptions("", {});
  options.mode = slam::PipelineMode::kLockstep;
  options.semantic.enabled = false;
  options.tracker.collapse_depth_ratio = collapse_depth_ratio;
  slam::System system(flight.camera, options, LoadVocabulary(""), nullptr, std::nullopt);
  for (size_t k = 0; k < flight.gray.size(); ++k)
    system.Track(flight.gray[k], flight.truth[k].t_ns);
  system.Finish();
  return {system.Stats().resets, system.FrameTrajectory()};
}

// Estimated path length per true metre over frames [from, from + count) of
// the trajectory.
double PathPerTrueMetre(const std::vector<slam::StampedPose>& estimate, size_t from,
                        size_t count) {
  const Flight& flight = SeedFour();
  std::map<slam::TimestampNs, Eigen::Vector3d> truth_centre;
  for (const slam::StampedPose& p : flight.truth)
    truth_centre[p.t_ns] = p.world_from_cam.translation;
  double slam_m = 0.0, true_m = 0.0;
  for (size_t k = from + 1; k < std::min(from + count, estimate.size()); ++k) {
    slam_m += (estimate[k].world_from_cam.translation -
               estimate[k - 1].world_from_cam.translation)
                  .norm();
    true_m += (truth_centre.at(estimate[k].t_ns) - truth_centre.at(estimate[k - 1].t_ns))
                  .norm();
  }
  return true_m > 0.0 ? slam_m / true_m : 0.0;
}

TEST(YoungMapCollapse, WithoutTheRuleSeedFoursFirstMapShrinks) {
  const SlamRun kept = Fly(0.0);
  EXPECT_EQ(kept.resets, 0);
  ASSERT_GT(kept.trajectory.size(), 40u);
  const double early = PathPerTrueMetre(kept.trajectory, 0, 10);
  const double late = PathPerTrueMetre(kept.trajectory, kept.trajectory.size() - 10, 10);
  std::printf("rule off: %zu poses from %.2f s; path per true metre %.4f -> %.4f\n",
              kept.trajectory.size(), slam::NsToSeconds(kept.trajectory.front().t_ns),
              early, late);
  EXPECT_LT(late, early / 10.0) << "seed 4 no longer collapses: see the file comment";
}

TEST(YoungMapCollapse, TheRuleStartsOverAndTheNewMapHoldsItsScale) {
  const SlamRun started_over = Fly(slam::Tracker::Options().collapse_depth_ratio);
  EXPECT_GE(started_over.resets, 1);
  ASSERT_GT(started_over.trajectory.size(), 20u);
  const double early = PathPerTrueMetre(started_over.trajectory, 0, 10);
  const double late =
      PathPerTrueMetre(started_over.trajectory, started_over.trajectory.size() - 10, 10);
  std::printf(
      "rule on: %d resets, %zu poses from %.2f s; path per true metre %.4f -> %.4f\n",
      started_over.resets, started_over.trajectory.size(),
      slam::NsToSeconds(started_over.trajectory.front().t_ns), early, late);
  EXPECT_GT(late, early / 3.0);
  EXPECT_LT(late, early * 3.0);
}

}  // namespace
}  // namespace ptisim::tools
