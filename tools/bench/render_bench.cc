// Rendering speed on the default scene at 640x480, beside a bare Embree
// ray-casting loop over the same BVH and rays in the same run (the baseline).
// Run: build/tools/render_bench --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true   (medians over repetitions)
// "Time" is wall time; "CPU" is the whole process's CPU time over all
// threads, so 2 / CPU is the frame rate two free cores would reach.

#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include "sim/render/embree_scene.h"
#include "sim/render/renderer.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/transform.h"

namespace ptisim::sim {
namespace {

const Scene& DefaultScene() {
  static const Scene scene =
      BuildScene(LoadSceneSpec(PTISIM_SOURCE_DIR "/scenes/miniature_t_tower.yaml"), 1);
  return scene;
}

RenderRequest OrbitView(int frame) {
  const double a = frame * 0.05;
  RenderRequest r;
  r.camera = slam::Camera::FromFov(640, 480, 78.0);
  r.world_from_cam =
      slam::LookAt({3.0 * std::cos(a), 3.0 * std::sin(a), 1.7}, {0, 0, 1.35});
  r.sun_sky.sun_direction = SunDirectionFromAzEl(135.0, 45.0);
  r.frame_index = frame;
  return r;
}

// Baseline: one rtcIntersect1 per pixel (primary rays only), rows in parallel.
void BM_BareEmbreePrimaryIntersect1(benchmark::State& state) {
  const EmbreeScene bvh(DefaultScene());
  const RenderRequest req = OrbitView(0);
  const Eigen::Matrix3f rot = req.world_from_cam.RotationMatrix().cast<float>();
  const Eigen::Vector3f org = req.world_from_cam.translation.cast<float>();
  const int w = req.camera.width, h = req.camera.height;
  std::vector<Eigen::Vector3f> dirs(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      dirs[y * w + x] = rot * req.camera.CamFromImg({x, y}).cast<float>();
  }
  std::vector<unsigned> ids(dirs.size());
  for (auto _ : state) {
    tbb::parallel_for(0, h, [&](int y) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (int x = 0; x < w; ++x) {
        RTCRayHit rh{};
        const Eigen::Vector3f& d = dirs[y * w + x];
        rh.ray.org_x = org.x();
        rh.ray.org_y = org.y();
        rh.ray.org_z = org.z();
        rh.ray.dir_x = d.x();
        rh.ray.dir_y = d.y();
        rh.ray.dir_z = d.z();
        rh.ray.tfar = INFINITY;
        rh.ray.mask = ~0u;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(bvh.handle(), &context, &rh);
        ids[y * w + x] = rh.hit.geomID;
      }
    });
    benchmark::DoNotOptimize(ids.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareEmbreePrimaryIntersect1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The full renderer: shading, textures, shadows, one specular bounce, sensor.
void BM_Render(benchmark::State& state) {
  Renderer::Options options;
  options.samples_per_pixel = static_cast<int>(state.range(0));
  options.shadows = state.range(1) != 0;
  options.specular_bounces = static_cast<int>(state.range(2));
  const Renderer renderer(DefaultScene(), options);
  int frame = 0;
  RenderedFrame f;  // reused, as a sequence writer does
  for (auto _ : state) {
    renderer.Render(OrbitView(frame++), &f);
    benchmark::DoNotOptimize(f.rgb.data);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Render)
    ->ArgNames({"spp", "shadows", "bounces"})
    ->Args({1, 1, 1})
    ->Args({1, 0, 0})
    ->Args({4, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The sensor alone (exposure, glare, noise, tone curve) on a rendered frame.
void BM_SensorApply(benchmark::State& state) {
  const Renderer renderer(DefaultScene(), Renderer::Options{});
  const RenderedFrame frame = renderer.Render(OrbitView(0));
  Sensor::Options options;
  options.num_threads = static_cast<int>(state.range(0));
  const Sensor sensor(options);
  RenderedFrame out;
  uint64_t i = 0;
  for (auto _ : state) {
    sensor.Apply(frame.radiance, frame.exposure_gain, 1, i++, &out);
    benchmark::DoNotOptimize(out.rgb.data);
  }
}
BENCHMARK(BM_SensorApply)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace ptisim::sim

BENCHMARK_MAIN();
