// Calibration: over 36 views of the default scene's circumvolant orbit (the
// layout of the default 60 s, 20 Hz sequence), the segnet-paper profile
// scores the paper's SegNet result, 92.3 % MPA and 88.6 % mIoU, within one
// point each.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/render/renderer.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "sim/segmenter/segmentation_metrics.h"
#include "sim/segmenter/segmenter.h"
#include "sim/segmenter/segmenter_io.h"
#include "slam/core/transform.h"

namespace ptisim::sim {
namespace {

constexpr int kViews = 36;
constexpr int kSequenceFrames = 1200;  // 60 s at 20 Hz per revolution

struct OrbitFrame {
  RenderedFrame frame;
  uint64_t frame_index = 0;  // index in the 1200-frame sequence
};

std::vector<OrbitFrame> RenderOrbit(int views) {
  const Scene scene = BuildScene(LoadSceneSpec("scenes/miniature_t_tower.yaml"), 1);
  const Renderer renderer(scene, Renderer::Options{});
  std::vector<OrbitFrame> frames(views);
  for (int k = 0; k < views; ++k) {
    const double a = 2.0 * M_PI * k / views;
    RenderRequest request;
    request.camera = slam::Camera::FromFov(640, 480, 78.0);
    request.world_from_cam =
        slam::LookAt({3.0 * std::cos(a), 3.0 * std::sin(a), 1.7}, {0, 0, 1.35});
    request.sun_sky.sun_direction = SunDirectionFromAzEl(135.0, 45.0);
    frames[k].frame_index = static_cast<uint64_t>(k) * kSequenceFrames / views;
    request.frame_index = frames[k].frame_index;
    frames[k].frame = renderer.Render(request);
  }
  return frames;
}

SegmentationMetrics Score(const std::vector<OrbitFrame>& frames,
                          const SimulatedSegmenter::Options& options, uint64_t seed) {
  const SimulatedSegmenter segmenter(options);
  SegmentationMetrics m;
  for (const OrbitFrame& f : frames) {
    m.Accumulate(segmenter.Segment(f.frame, seed, f.frame_index),
                 InsulatorTruth(f.frame.object_class));
  }
  return m;
}

void Print(const char* what, const SegmentationMetrics& m) {
  std::printf(
      "%-14s MPA %.2f %%  mIoU %.2f %%  (insulator acc %.2f %% IoU %.2f %%, background "
      "acc "
      "%.3f %% IoU %.3f %%; TP %lld FP %lld FN %lld)\n",
      what, 100 * m.MPA(), 100 * m.MIoU(), 100 * m.InsulatorAccuracy(),
      100 * m.InsulatorIoU(), 100 * m.BackgroundAccuracy(), 100 * m.BackgroundIoU(),
      static_cast<long long>(m.true_positive), static_cast<long long>(m.false_positive),
      static_cast<long long>(m.false_negative));
}

TEST(SegmenterCalibration, SegnetPaperMatchesThePaperOnTheDefaultOrbit) {
  const std::vector<OrbitFrame> frames = RenderOrbit(kViews);
  int64_t insulator = 0, blinded = 0;
  for (const OrbitFrame& f : frames) {
    const cv::Mat truth = InsulatorTruth(f.frame.object_class);
    insulator += cv::countNonZero(truth);
    blinded += cv::countNonZero(truth & ((f.frame.glint | f.frame.saturated) / 255));
  }
  std::printf("%d views: insulator %.2f %% of pixels, %.1f %% of them glinting/clipped\n",
              kViews, 100.0 * insulator / (kViews * 640.0 * 480.0),
              100.0 * blinded / insulator);

  const SegmentationMetrics perfect =
      Score(frames, SimulatedSegmenter::Profile("perfect"), 1);
  Print("perfect", perfect);
  EXPECT_EQ(perfect.false_positive + perfect.false_negative, 0);

  const auto start = std::chrono::steady_clock::now();
  const SegmentationMetrics paper =
      Score(frames, SimulatedSegmenter::Profile("segnet-paper"), 1);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
          .count();
  Print("segnet-paper", paper);
  std::printf("segnet-paper: %.1f ms per 640x480 frame\n", ms / kViews);
  EXPECT_NEAR(100 * paper.MPA(), 92.3, 1.0);
  EXPECT_NEAR(100 * paper.MIoU(), 88.6, 1.0);

  for (const char* name : {"noisy", "poor"}) {
    const SegmentationMetrics m = Score(frames, SimulatedSegmenter::Profile(name), 1);
    Print(name, m);
    EXPECT_LT(m.MIoU(), paper.MIoU());
  }
}

// Recalibration aid, run by hand after renderer changes: each line of
// PTISIM_SEGMENTER_SWEEP (segmenter YAML over segnet-paper) is scored with
// seeds 1 and 2 on PTISIM_SEGMENTER_VIEWS orbit views (default 36), e.g.
//   PTISIM_SEGMENTER_SWEEP=$'{edge_bias_px: -0.4}\n{fill_gaps_px: 2}'
//   sim_segmenter_calibration_test --gtest_also_run_disabled_tests
//       --gtest_filter='*Sweep*'   (from the repository root)
TEST(SegmenterCalibration, DISABLED_SweepOptionsFromTheEnvironment) {
  const char* sweep = std::getenv("PTISIM_SEGMENTER_SWEEP");
  const char* views = std::getenv("PTISIM_SEGMENTER_VIEWS");
  ASSERT_NE(sweep, nullptr) << "set PTISIM_SEGMENTER_SWEEP";
  const std::vector<OrbitFrame> frames = RenderOrbit(views ? std::atoi(views) : kViews);
  std::istringstream lines(sweep);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const SimulatedSegmenter::Options options =
        ReadSegmenterOptions(slam::YamlMap::Parse(line, "PTISIM_SEGMENTER_SWEEP"));
    std::printf("%s\n", line.c_str());
    for (uint64_t seed : {1, 2}) Print("", Score(frames, options, seed));
  }
}

}  // namespace
}  // namespace ptisim::sim
