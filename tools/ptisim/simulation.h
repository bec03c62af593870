#pragma once
// The simulated flight shared by `ptisim render` and `ptisim run`: scene,
// plan, lighting, renderer, lagged auto exposure and segmenter, loaded once,
// rendering one camera frame at a time.

#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/dataset/sequence_writer.h"
#include "sim/flight/flight_plan.h"
#include "sim/lighting/exposure_controller.h"
#include "sim/lighting/lighting.h"
#include "sim/lighting/lighting_record.h"
#include "sim/render/renderer.h"
#include "sim/scene/scene.h"
#include "sim/scene/scene_spec.h"
#include "sim/segmenter/segmenter.h"
#include "sim/sensors/gnss.h"
#include "slam/core/bounded_queue.h"
#include "slam/core/camera.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {

struct SimulationOptions {
  SceneOptions scene;
  std::string plan = "flightplans/circumvolant.yaml";
  std::string lighting = "scenes/lighting/normal.yaml";
  std::string size = "640x480";
  double hfov_deg = 78.0;
  int samples_per_pixel = 1;
  std::string segmenter = "segnet-paper";
  std::string gnss = "civilian";  // GNSS receiver profile (sim::GnssProfile)
  // Adds --plan, --lighting, --size, --hfov, --spp, --segmenter, --gnss (and
  // the scene options).
  void AddTo(CLI::App* app);
  // The files read: scene, plan and lighting (resolved as they are loaded).
  std::vector<std::string> InputPaths() const;
};

// What a simulation reads from its files, checked, before anything is built.
struct SimulationInputs {
  slam::Camera camera;
  sim::FlightPlan plan;
  sim::Lighting::Options lighting;
  sim::SimulatedSegmenter::Options segmenter;
  sim::SceneSpec scene;
  std::string scene_path;  // the plan's scene unless --scene was given
  sim::GnssProfile gnss;
};
// Reads every input of `options` with its --set overrides applied; throws
// InputError naming the file, line and field. Cheap: nothing is built.
SimulationInputs LoadSimulationInputs(const SimulationOptions& options);

// One rendered camera frame and what is known about it.
struct SimulatedFrame {
  sim::FramePoses poses;         // exact world_from_cam (ground truth)
  sim::LightingRecord lighting;  // sun, sky, exposure at this frame
  sim::FrameTruth truth;         // velocities
  cv::Mat segmentation;          // simulated segmenter's mask
};

class Simulation {
 public:
  // Loads every input; throws InputError naming the file on bad input.
  explicit Simulation(SimulationOptions options);

  // Camera frames of the plan.
  int FrameCount() const { return trajectory_->FrameCount(); }
  // Renders plan frame `plan_index` as the `k`-th frame of the output (frames
  // must come in order: exposure meters on the previous one).
  SimulatedFrame Render(int plan_index, int k, sim::RenderedFrame* frame);

  const slam::Camera& camera() const { return camera_; }
  const sim::Scene& scene() const { return *scene_; }
  const sim::FlightPlan& plan() const { return plan_; }
  const sim::Trajectory& trajectory() const { return *trajectory_; }
  // The GNSS receiver's fixes from the start to `until_s` (none for the
  // profile none), seeded by the scene seed.
  std::vector<sim::GnssFix> GnssFixes(double until_s) const;
  const sim::GnssOptions& gnss_options() const { return gnss_options_; }
  // The flight's start on the UTC clock, ns since 1970: the lighting's local
  // date and time at t = 0 (its nominal one when the sun is set by angles).
  slam::TimestampNs StartUtcNs() const;
  const SimulationOptions& options() const { return options_; }
  double fps() const { return plan_.camera.rate_hz; }

 private:
  SimulationOptions options_;
  slam::Camera camera_;
  sim::FlightPlan plan_;
  sim::Lighting::Options lighting_options_;
  std::unique_ptr<sim::SimulatedSegmenter> segmenter_;
  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::unique_ptr<sim::Trajectory> trajectory_;
  std::unique_ptr<sim::Lighting> lighting_;
  std::unique_ptr<sim::ExposureController> exposure_;
  double metered_ = 0.0;
  sim::GnssOptions gnss_options_;
};

// Renders a simulation's frames on a thread of its own, up to `depth` frames
// ahead of the caller, so that the next frames render while the caller works
// on this one (`ptisim run`: while the SLAM tracks and maps). The frames are
// exactly Simulation::Render's, in order: a frame depends only on the ones
// before it (exposure meters on the previous frame), never on the consumer.
class RenderAhead {
 public:
  struct Item {
    int k = 0;                 // output frame index
    SimulatedFrame simulated;  // poses, lighting, truth, segmentation
    sim::RenderedFrame frame;  // the images
    double render_ms = 0.0;    // wall time of Render (overlaps the caller's work)
  };

  // Frames rendered ahead by default: enough to keep rendering through a
  // keyframe's local mapping in lockstep (about 100 ms, two frames), about
  // 11 MB each. The default bench: 63.3 s wall with 8 against 64.9 s with 2,
  // peak memory 517 against 450 MiB (one run each); 32 gained under 1 s more
  // for 200 MiB.
  static constexpr size_t kDefaultDepth = 8;

  // Renders output frames 0..frames-1 (plan frame k * stride): on a thread
  // of its own up to `depth` frames ahead, or with depth 0 in the caller's
  // thread at each Next() (rendering in turn: module timings free of the
  // contention). `simulation` must outlive this object and not be used
  // meanwhile.
  RenderAhead(Simulation* simulation, int frames, int stride = 1,
              size_t depth = kDefaultDepth);
  // Stops the thread (frames not taken are dropped).
  ~RenderAhead();
  RenderAhead(const RenderAhead&) = delete;
  RenderAhead& operator=(const RenderAhead&) = delete;

  // The next frame in order; nullopt after the last. Rethrows what rendering
  // threw.
  std::optional<Item> Next();

 private:
  Item RenderFrame(int k) const;  // output frame k, timed
  void RenderLoop();

  Simulation* simulation_;
  int frames_, stride_;
  int next_ = 0;  // the next frame to render in the caller's thread (depth 0)
  slam::BoundedQueue<Item> queue_;
  std::exception_ptr error_;  // written by the thread before it closes the queue
  std::thread thread_;        // not started for depth 0
};

}  // namespace ptisim::tools
