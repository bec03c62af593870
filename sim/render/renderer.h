#pragma once
// The Embree ray tracer: renders what a camera at a pose sees of a Scene
// under a SunSky, with exact per-pixel ground truth. Tiles are traced in
// parallel as coherent ray streams; the image goes through the Sensor.

#include <memory>
#include <optional>

#include "sim/render/frame.h"
#include "sim/render/sensor.h"
#include "sim/render/sun_sky.h"
#include "sim/scene/scene.h"
#include "slam/core/camera.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::sim {

// One view to render.
struct RenderRequest {
  slam::Camera camera;
  slam::Rigid3d world_from_cam;  // pose at mid-exposure
  // Pose when the shutter closes; with samples_per_pixel > 1 the samples
  // spread over [2 mid - close, close] (motion blur). Unset: no motion.
  std::optional<slam::Rigid3d> world_from_cam_shutter_close;
  SunSky sun_sky;
  slam::TimestampNs t_ns = 0;
  uint64_t frame_index = 0;    // decorrelates noise and jitter between frames
  double exposure_gain = 0.0;  // radiance -> exposed units; <= 0 meters this frame (auto)
};

class Renderer {
 public:
  struct Options {
    int samples_per_pixel = 1;  // 1: pixel centres; > 1: stratified jitter (AA) and time
    bool shadows = true;        // trace sun shadow rays (soft: jittered over the disc)
    int specular_bounces = 1;   // 0: analytic sky reflection only; 1: trace mirror rays
    float mirror_roughness = 0.3f;  // materials smoother than this trace reflection rays
    float texture_lod_bias = 0.0f;  // added to the mip level (negative: sharper)
    float glint_threshold =
        1.0f;             // exposed specular value above which a pixel is a glint
    int tile_size = 16;   // pixels per tile side
    int num_threads = 0;  // 0: all cores (TBB default); 1: serial
    uint64_t seed = 1;    // drives jitter, soft shadows and sensor noise
    Sensor::Options sensor;
    // True when all fields are in range.
    bool Check() const;
  };

  // Builds the Embree BVH of `scene` (kept by reference: it must outlive the
  // renderer). Throws slam::InputError for bad options.
  Renderer(const Scene& scene, const Options& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders one frame with all ground-truth layers. Thread-safe.
  RenderedFrame Render(const RenderRequest& request) const;
  // The same into `out`, reusing its buffers when the size matches (the
  // fast path for sequences).
  void Render(const RenderRequest& request, RenderedFrame* out) const;

  // Distance along a world ray to the first surface, or nullopt (for tests
  // and flight-plan safety checks).
  std::optional<double> CastRay(const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& direction) const;
  // Distance from a point to the nearest surface, capped at max_distance_m.
  double DistanceToGeometry(const Eigen::Vector3d& point, double max_distance_m) const;

  const Options& options() const { return options_; }
  const Scene& scene() const { return scene_; }

 private:
  struct Impl;
  const Scene& scene_;
  Options options_;
  Sensor sensor_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptisim::sim
