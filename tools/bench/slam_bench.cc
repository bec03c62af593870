// SLAM speed (Google Benchmark): tracking time per frame on the default orbit
// at 640x480 in lockstep mode (mapping and loop closing run between frames and
// are not counted), beside the ORB extraction alone as the baseline of the
// same run. Frames are rendered once before timing.
//
//   build/tools/slam_bench --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true

#include <algorithm>

#include <benchmark/benchmark.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/frontend/orb_extractor.h"
#include "slam/pipeline/system.h"
#include "tools/ptisim/simulation.h"
#include "tools/ptisim/slam_results.h"

namespace {

using namespace ptisim;

struct Frames {
  slam::Camera camera;
  std::vector<cv::Mat> gray;
  std::vector<int64_t> t_ns;
};

const Frames& Orbit() {
  static const Frames frames = [] {
    tools::SimulationOptions o;
    o.scene.scene = "scenes/miniature_t_tower.yaml";
    tools::Simulation simulation(o);
    Frames f;
    f.camera = simulation.camera();
    sim::RenderedFrame frame;
    const int count = std::min(300, simulation.FrameCount());
    for (int k = 0; k < count; ++k) {
      const tools::SimulatedFrame s = simulation.Render(k, k, &frame);
      cv::Mat gray;
      cv::cvtColor(frame.rgb, gray, cv::COLOR_RGB2GRAY);
      f.gray.push_back(gray);
      f.t_ns.push_back(s.poses.t_ns);
    }
    return f;
  }();
  return frames;
}

void BM_OrbExtraction(benchmark::State& state) {
  const Frames& f = Orbit();
  const slam::OrbExtractor extractor(slam::OrbExtractor::Options{});
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(extractor.Extract(f.gray[k++ % f.gray.size()]));
  }
}
BENCHMARK(BM_OrbExtraction)->Unit(benchmark::kMillisecond);

// Baseline in the same run: OpenCV's own ORB with the same feature count,
// levels and scale, but no spreading over cells.
void BM_OrbExtractionOpenCvBaseline(benchmark::State& state) {
  const Frames& f = Orbit();
  const slam::OrbExtractor::Options options;
  cv::Ptr<cv::ORB> orb = cv::ORB::create(
      options.num_features, static_cast<float>(options.scale_factor), options.num_levels);
  size_t k = 0;
  for (auto _ : state) {
    std::vector<cv::KeyPoint> keypoints;
    cv::Mat descriptors;
    orb->detectAndCompute(f.gray[k++ % f.gray.size()], cv::noArray(), keypoints,
                          descriptors);
    benchmark::DoNotOptimize(descriptors.data);
  }
}
BENCHMARK(BM_OrbExtractionOpenCvBaseline)->Unit(benchmark::kMillisecond);

// One iteration = one frame tracked; the clock counts Track()'s own time.
void BM_TrackFrame(benchmark::State& state) {
  const Frames& f = Orbit();
  auto system = std::make_unique<slam::System>(f.camera, slam::SystemOptions{},
                                               tools::LoadVocabulary(""));
  size_t k = 0;
  std::vector<double> track_ms, extract_ms;
  for (auto _ : state) {
    if (k == f.gray.size()) {
      state.PauseTiming();
      system = std::make_unique<slam::System>(f.camera, slam::SystemOptions{},
                                              tools::LoadVocabulary(""));
      k = 0;
      state.ResumeTiming();
    }
    const slam::TrackResult r = system->Track(f.gray[k], f.t_ns[k]);
    ++k;
    track_ms.push_back(r.track_ms);
    extract_ms.push_back(r.extract_ms);
    state.SetIterationTime(r.track_ms / 1000.0);
  }
  // The figure the issue asks for is the median per frame.
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["median_ms"] = median(track_ms);
  state.counters["extract_median_ms"] = median(extract_ms);
}
BENCHMARK(BM_TrackFrame)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(300);

}  // namespace

BENCHMARK_MAIN();
