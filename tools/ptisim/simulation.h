#pragma once
// The simulated flight shared by `ptisim render` and `ptisim run`: scene,
// plan, lighting, renderer, lagged auto exposure and segmenter, loaded once,
// rendering one camera frame at a time.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/dataset/sequence_writer.h"
#include "sim/flight/flight_plan.h"
#include "sim/lighting/exposure_controller.h"
#include "sim/lighting/lighting.h"
#include "sim/lighting/lighting_record.h"
#include "sim/render/renderer.h"
#include "sim/scene/scene.h"
#include "sim/segmenter/segmenter.h"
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
  // Adds --plan, --lighting, --size, --hfov, --spp, --segmenter (and the scene options).
  void AddTo(CLI::App* app);
};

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
};

}  // namespace ptisim::tools
