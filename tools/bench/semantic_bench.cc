// Semantic-positioning speed (Google Benchmark): one batch of the
// fusion-based direct method at N = 10 on the default orbit at 640x480 - grid
// RoIs of the reference keyframe's simulated segmentation, epipolar search,
// ZNCC and inverse-depth fusion over the 9 later keyframes, then the
// statistical filter and centroid per RoI. Keyframes are taken every 10
// frames (0.5 s) with their exact poses and rendered once before timing; the
// batch is what the semantic thread runs, minus association. The baseline
// of the same run is the batch on one thread (cv::setNumThreads(1)).
//
//   build/tools/semantic_bench --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true

#include <algorithm>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/semantic/batch_positioning.h"
#include "slam/semantic/direct_depth.h"
#include "slam/semantic/grid_roi.h"
#include "tools/ptisim/simulation.h"

namespace {

using namespace ptisim;

struct Batch {
  slam::Camera camera;
  std::vector<slam::DepthView> views;  // reference first
  cv::Mat reference_mask;
};

constexpr int kWindow = 10;
constexpr int kKeyframeSpacing = 10;  // frames
constexpr int kFirstFrame = 200;      // past the take-off ramp, insulators in view
// The scene depth the SLAM would pass (median map-point depth), m: the orbit's
// distance to the tower.
constexpr double kSceneDepthM = 3.0;

const Batch& DefaultOrbitBatch() {
  static const Batch batch = [] {
    tools::SimulationOptions o;
    o.scene.scene = "scenes/miniature_t_tower.yaml";
    tools::Simulation simulation(o);
    Batch b;
    b.camera = simulation.camera();
    sim::RenderedFrame frame;
    const int last = kFirstFrame + (kWindow - 1) * kKeyframeSpacing;
    for (int k = 0; k <= last; ++k) {
      const tools::SimulatedFrame s = simulation.Render(k, k, &frame);
      if (k < kFirstFrame || (k - kFirstFrame) % kKeyframeSpacing != 0) continue;
      cv::Mat gray;
      cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
      b.views.push_back({gray, s.poses.world_from_cam.Inverse()});
      if (b.reference_mask.empty()) b.reference_mask = s.segmentation.clone();
    }
    return b;
  }();
  return batch;
}

// One iteration = one batch; counters give the pixels and points it handled.
void RunBatch(benchmark::State& state) {
  const Batch& b = DefaultOrbitBatch();
  const std::vector<slam::DepthView> later(b.views.begin() + 1, b.views.end());
  slam::DirectDepthStats stats;
  size_t points = 0;
  for (auto _ : state) {
    const std::vector<slam::GridRoi> rois =
        slam::ExtractGridRois(b.reference_mask, slam::GridRoiOptions{});
    cv::Mat mask = cv::Mat::zeros(b.reference_mask.size(), CV_8UC1);
    for (const slam::GridRoi& roi : rois)
      if (!roi.touches_border) mask.setTo(255, roi.mask);
    const std::vector<slam::DepthPixel> pixels =
        slam::EstimateDepths(b.camera, b.views.front(), later, mask, kSceneDepthM,
                             slam::DirectDepthOptions{}, &stats);
    points = 0;
    for (const slam::GridRoi& roi : rois) {
      if (roi.touches_border) continue;
      std::vector<Eigen::Vector3d> cloud;
      for (const slam::DepthPixel& p : pixels)
        if (roi.mask.at<uint8_t>(p.pixel.y(), p.pixel.x()) != 0)
          cloud.push_back(p.point_ref);
      if (const auto o = slam::PositionObject(cloud, slam::BatchPositioningOptions{}))
        points += o->inliers.size();
    }
    benchmark::DoNotOptimize(points);
  }
  state.counters["selected_px"] = stats.selected;
  state.counters["searches"] = stats.searched;
  state.counters["kept_px"] = stats.kept;
  state.counters["points"] = static_cast<double>(points);
}

void BM_SemanticBatch(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int before = cv::getNumThreads();
  cv::setNumThreads(threads);
  RunBatch(state);
  cv::setNumThreads(before);
}
// 1 thread: the baseline; 2: the 2 cores of the target machine.
BENCHMARK(BM_SemanticBatch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
