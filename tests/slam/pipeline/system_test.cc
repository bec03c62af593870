// The whole SLAM pipeline on a short rendered orbit (320x240, 1.25 laps in
// 25 s at 20 Hz, so that the end revisits the start): it must initialise,
// track every frame after that, close the loop and stay within a small ATE;
// and lockstep runs must be bit-identical.

#include "slam/pipeline/system.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "slam/eval/trajectory_error.h"
#include "tests/slam/testing/trajectory_expect.h"
#include "tools/ptisim/simulation.h"
#include "tools/ptisim/slam_results.h"

namespace ptisim::slam {
namespace {

struct RenderedOrbit {
  Camera camera;
  std::vector<cv::Mat> gray;
  std::vector<StampedPose> truth;
};

const RenderedOrbit& Orbit() {
  static const RenderedOrbit orbit = [] {
    tools::SimulationOptions o;
    o.size = "320x240";
    o.scene.scene = "scenes/miniature_t_tower.yaml";
    o.scene.sets = {"plan.duration_s=25", "plan.laps=1.25", "plan.ramp_s=1"};
    tools::Simulation simulation(o);
    RenderedOrbit r;
    r.camera = simulation.camera();
    sim::RenderedFrame frame;
    for (int k = 0; k < simulation.FrameCount(); ++k) {
      const tools::SimulatedFrame s = simulation.Render(k, k, &frame);
      cv::Mat gray;
      cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
      r.gray.push_back(gray);
      r.truth.push_back({s.poses.t_ns, s.poses.world_from_cam});
    }
    return r;
  }();
  return orbit;
}

std::unique_ptr<System> RunSlam(const RenderedOrbit& orbit, size_t frames) {
  SystemOptions options;
  auto system =
      std::make_unique<System>(orbit.camera, options, tools::LoadVocabulary(""));
  for (size_t k = 0; k < std::min(frames, orbit.gray.size()); ++k) {
    system->Track(orbit.gray[k], orbit.truth[k].t_ns);
  }
  system->Finish();
  return system;
}

TEST(System, TracksAShortOrbitAndClosesTheLoop) {
  const RenderedOrbit& orbit = Orbit();
  ASSERT_EQ(orbit.gray.size(), 500u);
  const std::unique_ptr<System> system = RunSlam(orbit, orbit.gray.size());
  const SystemStats stats = system->Stats();
  int first_tracked = -1;
  for (const FrameRecord& f : system->frames()) {
    if (f.state == TrackingState::kOk) {
      first_tracked = static_cast<int>(f.frame_index);
      break;
    }
  }
  ASSERT_GE(first_tracked, 0) << "never initialised";
  EXPECT_LT(first_tracked, 60);
  EXPECT_EQ(stats.lost_frames, 0);
  EXPECT_EQ(stats.resets, 0);
  EXPECT_GE(stats.loops_closed, 1);
  const AteResult ate =
      ComputeAte(system->FrameTrajectory(), orbit.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  EXPECT_GT(ate.matched, 440);
  // 3 m orbit radius, half resolution, three times the default angular
  // speed: measured 3.5 cm; without the loop closure it was over 10 cm.
  EXPECT_LT(ate.resultant.rmse, 0.06) << "ATE RMSE " << ate.resultant.rmse << " m";
  std::printf(
      "short orbit: %d keyframes, %d points, %d loops, ATE RMSE %.4f m max %.4f m\n",
      stats.keyframes, stats.points, stats.loops_closed, ate.resultant.rmse,
      ate.resultant.max);
}

TEST(System, LockstepRunsAreBitIdentical) {
  const RenderedOrbit& orbit = Orbit();
  const std::unique_ptr<System> a = RunSlam(orbit, 160);
  const std::unique_ptr<System> b = RunSlam(orbit, 160);
  testing::ExpectBitIdenticalTrajectories(a->FrameTrajectory(), b->FrameTrajectory(),
                                          100);
  EXPECT_EQ(a->Stats().points, b->Stats().points);
}

}  // namespace
}  // namespace ptisim::slam
