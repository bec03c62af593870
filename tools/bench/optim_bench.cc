// Speed of the slam/optim problems on synthetic scenes (tests/slam/optim/
// synthetic_scene.h): motion-only BA as tracking calls it per frame, local BA
// of 10 keyframes x 1000 points, and a 100-keyframe Sim(3) loop.
// Run: build/tools/optim_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true   (medians over repetitions)
// Single-threaded Ceres throughout (the library default).

#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "slam/core/random.h"
#include "slam/optim/bundle_adjustment.h"
#include "slam/optim/pose_graph.h"
#include "slam/optim/pose_optimizer.h"
#include "tests/slam/optim/synthetic_scene.h"

namespace ptisim::slam {
namespace {

// Tracking: `range(0)` matches (1 px noise at octave 0, 5% gross outliers)
// and a predicted pose 2 degrees and 0.2 m off.
void BM_OptimizePose(benchmark::State& state) {
  testing::SyntheticSceneOptions o;
  o.num_cameras = 1;
  o.num_points = static_cast<int>(state.range(0));
  o.noise_px = 1.0;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(o);
  std::vector<PoseObservation> matches;
  Rng rng(2);
  for (const auto& obs : scene.observations) {
    matches.push_back({scene.points_world[obs.point], obs.pixel, obs.inv_sigma2});
    if (matches.size() % 20 == 0) matches.back().pixel += Eigen::Vector2d(30, -20);
  }
  const Rigid3d start =
      testing::Perturb(scene.cam_from_world[0], 2.0 * M_PI / 180.0, 0.2, &rng);
  std::vector<bool> inlier;
  int num_inliers = 0;
  for (auto _ : state) {
    Rigid3d pose = start;
    num_inliers =
        OptimizePose(PoseOptimizerOptions(), scene.camera, matches, &pose, &inlier)
            .num_inliers;
    benchmark::DoNotOptimize(pose);
  }
  state.counters["inliers"] = num_inliers;
}
BENCHMARK(BM_OptimizePose)->Arg(100)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);

// Local BA: 10 keyframes (2 fixed) x 1000 points, every point in every
// keyframe (10000 observations), 0.5 px noise, cameras 0.3 deg / 5 cm and
// points 3 cm off.
void BM_BundleAdjust(benchmark::State& state) {
  testing::SyntheticSceneOptions o;
  o.num_cameras = 10;
  o.num_points = 1000;
  o.noise_px = 0.5;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(o);
  BaProblem start;
  start.cam_from_world = scene.cam_from_world;
  start.points_world = scene.points_world;
  for (int c = 0; c < o.num_cameras; ++c) start.camera_fixed.push_back(c < 2);
  for (const auto& obs : scene.observations) {
    start.observations.push_back({obs.camera, obs.point, obs.pixel, obs.inv_sigma2});
  }
  Rng rng(3);
  for (int c = 2; c < o.num_cameras; ++c) {
    start.cam_from_world[c] =
        testing::Perturb(start.cam_from_world[c], 0.3 * M_PI / 180.0, 0.05, &rng);
  }
  for (Eigen::Vector3d& x : start.points_world) {
    x += 0.03 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
  }
  BaSummary summary;
  for (auto _ : state) {
    state.PauseTiming();
    BaProblem problem = start;
    state.ResumeTiming();
    summary = BundleAdjust(BundleAdjustmentOptions(), scene.camera, &problem);
    benchmark::DoNotOptimize(problem.points_world.data());
  }
  state.counters["observations"] = static_cast<double>(start.observations.size());
  state.counters["iterations"] = summary.iterations;
  state.counters["final_rms_px"] = summary.final_rms_px;
}
BENCHMARK(BM_BundleAdjust)->Unit(benchmark::kMillisecond);

// Essential graph after a loop: 100 keyframes on a circle, odometry edges
// k -> k+1 and k -> k+2 with 1% scale drift and a small rotation / translation
// bias per step, one loop edge; keyframe 0 fixed.
void BM_OptimizePoseGraph(benchmark::State& state) {
  constexpr int kNodes = 100;
  std::vector<Sim3d> truth;
  for (int k = 0; k < kNodes; ++k) {
    const double a = 2 * M_PI * k / kNodes;
    const Rigid3d pose =
        LookAt({20 * std::cos(a), 20 * std::sin(a), 2.0}, Eigen::Vector3d(0, 0, 2))
            .Inverse();
    truth.emplace_back(1.0, pose.rotation, pose.translation);
  }
  Rng rng(4);
  const Sim3d drift(1.01, testing::RandomRotation(0.2 * M_PI / 180.0, &rng),
                    Eigen::Vector3d(0.02, -0.01, 0.02));
  PoseGraph start;
  start.fixed.assign(kNodes, false);
  start.fixed[0] = true;
  start.cam_from_world.push_back(truth[0]);
  for (int k = 0; k + 1 < kNodes; ++k) {
    const Sim3d measured = drift * (truth[k + 1] * truth[k].Inverse());
    start.edges.push_back({k, k + 1, measured, 1.0});
    start.cam_from_world.push_back(measured * start.cam_from_world.back());
    if (k + 2 < kNodes) {
      start.edges.push_back(
          {k, k + 2, drift * drift * (truth[k + 2] * truth[k].Inverse()), 1.0});
    }
  }
  start.edges.push_back({kNodes - 1, 0, truth[0] * truth[kNodes - 1].Inverse(), 1.0});
  PoseGraphSummary summary;
  for (auto _ : state) {
    PoseGraph graph = start;
    summary = OptimizePoseGraph(PoseGraphOptions(), &graph);
    benchmark::DoNotOptimize(graph.cam_from_world.data());
  }
  state.counters["iterations"] = summary.iterations;
}
BENCHMARK(BM_OptimizePoseGraph)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ptisim::slam

BENCHMARK_MAIN();
