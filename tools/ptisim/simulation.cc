#include "tools/ptisim/simulation.h"

#include <algorithm>

#include "slam/core/check.h"
#include "slam/core/time.h"

namespace ptisim::tools {

void SimulationOptions::AddTo(CLI::App* app) {
  scene.AddTo(app);
  app->add_option("--plan", plan, "flight plan YAML (flightplans/*.yaml)")
      ->capture_default_str();
  app->add_option("--lighting", lighting,
                  "lighting scenario YAML (scenes/lighting/*.yaml)")
      ->capture_default_str();
  app->add_option("--size", size, "image size WxH")->capture_default_str();
  AddHfovFlag(app, &hfov_deg)->capture_default_str();
  AddSppFlag(app, &samples_per_pixel)->capture_default_str();
  AddSegmenterFlag(app, &segmenter)->capture_default_str();
  AddGnssFlag(app, &gnss)->capture_default_str();
}

std::vector<std::string> SimulationOptions::InputPaths() const {
  return {ResolveDataPath(scene.scene), ResolveDataPath(plan), ResolveDataPath(lighting)};
}

SimulationInputs LoadSimulationInputs(const SimulationOptions& o) {
  const std::vector<slam::YamlOverride> overrides = ParseOverrides(o.scene.sets);
  SimulationInputs in;
  int width = 0, height = 0;
  ParseSize(o.size, "--size", &width, &height);
  in.camera = slam::Camera::FromFov(width, height, o.hfov_deg);
  in.plan = sim::LoadFlightPlan(ResolveDataPath(o.plan), overrides);
  in.scene_path =
      !o.scene.scene_given && !in.plan.scene.empty() ? in.plan.scene : o.scene.scene;
  in.lighting = sim::LoadLightingOptions(ResolveDataPath(o.lighting), overrides);
  in.lighting.seed = o.scene.seed;
  in.segmenter = sim::SimulatedSegmenter::Profile(o.segmenter);
  in.scene = sim::LoadSceneSpec(ResolveDataPath(in.scene_path), overrides);
  in.gnss = sim::GnssProfile::Named(o.gnss);
  return in;
}

Simulation::Simulation(SimulationOptions o) : options_(std::move(o)) {
  // Inputs first, so bad files fail before anything is built or written.
  SimulationInputs in = LoadSimulationInputs(options_);
  camera_ = in.camera;
  plan_ = std::move(in.plan);
  options_.scene.scene = in.scene_path;
  lighting_options_ = in.lighting;
  segmenter_ = std::make_unique<sim::SimulatedSegmenter>(in.segmenter);
  scene_ = std::make_unique<sim::Scene>(BuildSceneLogged(in.scene, options_.scene.seed));
  sim::Renderer::Options render_options;
  render_options.samples_per_pixel = options_.samples_per_pixel;
  render_options.seed = options_.scene.seed;
  renderer_ = std::make_unique<sim::Renderer>(*scene_, render_options);
  trajectory_ = std::make_unique<sim::Trajectory>(
      sim::BuildTrajectory(plan_, {scene_.get(),
                                   [this](const Eigen::Vector3d& p, double max_m) {
                                     return renderer_->DistanceToGeometry(p, max_m);
                                   },
                                   options_.scene.seed}));
  lighting_ = std::make_unique<sim::Lighting>(lighting_options_, scene_->anchor);
  exposure_ = std::make_unique<sim::ExposureController>(lighting_options_.exposure);
  gnss_options_.profile = in.gnss;
  gnss_options_.seed = options_.scene.seed;
}

slam::TimestampNs Simulation::StartUtcNs() const {
  const sim::Lighting::SunOptions& sun = lighting_options_.sun;
  constexpr double kUnixEpochJulianDay = 2440587.5;
  const double days =
      sim::JulianDayFromLocal(sun.local_time, sun.utc_offset_h) - kUnixEpochJulianDay;
  return static_cast<slam::TimestampNs>(std::llround(days * 86400.0)) *
         slam::kNsPerSecond;
}

std::vector<sim::GnssFix> Simulation::GnssFixes(double until_s) const {
  const slam::EnuFrame enu({scene_->anchor.latitude_deg, scene_->anchor.longitude_deg,
                            scene_->anchor.altitude_m});
  return sim::SimulateGnss([this](double t) { return trajectory_->Evaluate(t); }, until_s,
                           gnss_options_, enu);
}

SimulatedFrame Simulation::Render(int plan_index, int k, sim::RenderedFrame* frame) {
  SimulatedFrame out;
  out.poses = trajectory_->Frame(plan_index);
  const double t_s = slam::NsToSeconds(out.poses.t_ns);
  sim::RenderRequest request;
  request.camera = camera_;
  request.world_from_cam = out.poses.world_from_cam;
  if (plan_.camera.exposure_s > 0.0 && options_.samples_per_pixel > 1) {
    request.world_from_cam_shutter_close = out.poses.world_from_cam_shutter_close;
  }
  request.sun_sky = lighting_->At(t_s);
  request.t_ns = out.poses.t_ns;
  request.frame_index = static_cast<uint64_t>(k);
  // Cameras meter on the previous frame; the first frame meters itself.
  request.exposure_gain = k == 0 ? 0.0 : exposure_->Update(t_s, metered_);
  renderer_->Render(request, frame);
  if (k == 0) exposure_->Update(t_s, frame->metered_gain);
  metered_ = frame->metered_gain;
  out.segmentation =
      segmenter_->Segment(*frame, options_.scene.seed, static_cast<uint64_t>(k));
  out.lighting = sim::MakeLightingRecord(t_s, request.sun_sky, frame->exposure_gain);
  sim::RecordImageFractions(*frame, &out.lighting);
  out.lighting.sun_angle_deg =
      sim::SunRelativeToLook(request.sun_sky,
                             out.poses.world_from_cam.RotationMatrix().col(2))
          .angle_deg;
  const sim::MotionState motion = trajectory_->EvaluateNs(out.poses.t_ns);
  out.truth = sim::FrameTruth{motion.velocity_mps, motion.angular_velocity_radps};
  return out;
}

RenderAhead::RenderAhead(Simulation* simulation, int frames, int stride, size_t depth)
    : simulation_(simulation),
      frames_(frames),
      stride_(stride),
      queue_(std::max<size_t>(depth, 1)) {
  PTISIM_CHECK(simulation != nullptr && frames >= 0 && stride >= 1);
  if (depth > 0) thread_ = std::thread([this] { RenderLoop(); });
}

RenderAhead::~RenderAhead() {
  queue_.Close();  // a thread blocked on a full queue gives up
  if (thread_.joinable()) thread_.join();
}

RenderAhead::Item RenderAhead::RenderFrame(int k) const {
  Item item;
  item.k = k;
  const slam::Stopwatch clock;
  item.simulated = simulation_->Render(k * stride_, k, &item.frame);
  item.render_ms = clock.ElapsedMs();
  return item;
}

void RenderAhead::RenderLoop() {
  // The renderer keeps using every core, beside the SLAM's threads. Measured
  // on 400 frames of the default run, in pairs (this VM's timing noise is
  // about 10 %): 31.3 / 39.9 s wall, against 36.6 / 42.4 s with rendering
  // on one thread and 39.9 / 45.2 s rendering in turn with the SLAM.
  try {
    for (int k = 0; k < frames_; ++k) {
      if (!queue_.Push(RenderFrame(k))) return;  // the consumer has gone
    }
  } catch (...) {
    error_ = std::current_exception();
  }
  queue_.Close();
}

std::optional<RenderAhead::Item> RenderAhead::Next() {
  if (!thread_.joinable()) {
    if (next_ >= frames_) return std::nullopt;
    return RenderFrame(next_++);
  }
  std::optional<Item> item = queue_.Pop();
  // Closed and drained: the thread has finished writing error_.
  if (!item && error_) std::rethrow_exception(error_);
  return item;
}

}  // namespace ptisim::tools
