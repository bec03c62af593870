// Tracker on the synthetic flight of tests/slam/testing (the arc the
// threaded-pipeline test flies, rendered at 320 x 240), without local
// mapping: keyframes are switched off, so every frame is tracked against the
// two-keyframe map of initialisation and the tracker alone decides the poses.

#include "slam/frontend/tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "slam/eval/trajectory_error.h"
#include "tests/slam/testing/textured_world.h"

namespace ptisim::slam {
namespace {

struct Flight {
  Camera camera;
  synthetic::TexturedWorld world{synthetic::TexturedWorld::Options{}};
  std::vector<StampedPose> truth;  // world_from_cam per frame of the arc
  std::shared_ptr<const Vocabulary> vocabulary;
};

const Flight& TheFlight() {
  static const Flight flight = [] {
    Flight f;
    f.camera = synthetic::SmallCamera();
    f.world = synthetic::InspectionScene(7);
    f.truth = synthetic::ArcTrajectory(synthetic::ArcOptions{});
    f.vocabulary = std::make_shared<const Vocabulary>(
        Vocabulary::Load("assets/vocabulary/orb_vocabulary.bin"));
    return f;
  }();
  return flight;
}

// A tracker on its own map, fed rendered frames of the flight.
class TrackerRun {
 public:
  TrackerRun() : map_(ScalePyramid::Make(8, 1.2)) {
    Tracker::Options options;
    // No keyframe after initialisation (none is due before 1000 frames):
    // without local mapping a keyframe would bring no points.
    options.keyframe_max_frames = 1000;
    options.keyframe_min_frames = 1000;
    const Flight& flight = TheFlight();
    tracker_ = std::make_unique<Tracker>(flight.camera, options, flight.vocabulary.get(),
                                         &database_, &map_);
  }

  // Tracks the image seen from `world_from_cam` as frame `index`.
  TrackResult Track(const Rigid3d& world_from_cam, uint64_t index) {
    const Flight& flight = TheFlight();
    const TimestampNs t_ns =
        flight.truth[0].t_ns + static_cast<TimestampNs>(index) * kNsPerSecond / 20;
    return tracker_->Track(flight.world.RenderGray(flight.camera, world_from_cam), t_ns,
                           index, true);
  }

  const Map& map() const { return map_; }

 private:
  Map map_;
  KeyframeDatabase database_;
  std::unique_ptr<Tracker> tracker_;
};

// The tracked poses as world_from_cam, and the true ones at the same stamps.
struct Poses {
  std::vector<StampedPose> estimate, truth;
  void Add(const TrackResult& r, const Rigid3d& world_from_cam) {
    estimate.push_back({r.t_ns, r.cam_from_world.Inverse()});
    truth.push_back({r.t_ns, world_from_cam});
  }
};

// Initialises on the flight's first frames, then tracks `smooth` more;
// `next` is the frame after them. Null when no map was made within 80 frames.
std::unique_ptr<TrackerRun> Initialised(size_t smooth, size_t* next,
                                        std::vector<TrackResult>* results, Poses* poses) {
  const Flight& flight = TheFlight();
  auto run = std::make_unique<TrackerRun>();
  size_t k = 0;
  bool init = false;
  for (; k < 80 && !init; ++k)
    init = run->Track(flight.truth[k].world_from_cam, k).initialised;
  if (!init) return nullptr;
  for (size_t end = k + smooth; k < end; ++k) {
    results->push_back(run->Track(flight.truth[k].world_from_cam, k));
    poses->Add(results->back(), flight.truth[k].world_from_cam);
  }
  *next = k;
  return run;
}

// Position (truth metres) of a tracked pose brought into the truth frame by
// `truth_from_map`, and the error of its rotation relative to frame 0 of
// `poses` (degrees; gauge-free, where a similarity fitted to positions along
// a short arc leaves the rotation loose).
struct PoseError {
  double position_m = 0.0, rotation_deg = 0.0;
};
PoseError ErrorOf(const TrackResult& r, const Rigid3d& true_world_from_cam,
                  const Sim3d& truth_from_map, const Poses& poses) {
  const Rigid3d world_from_cam = r.cam_from_world.Inverse();
  PoseError e;
  e.position_m =
      (truth_from_map * world_from_cam.translation - true_world_from_cam.translation)
          .norm();
  const Eigen::Quaterniond estimate =
      poses.estimate[0].world_from_cam.rotation.conjugate() * world_from_cam.rotation;
  const Eigen::Quaterniond truth =
      poses.truth[0].world_from_cam.rotation.conjugate() * true_world_from_cam.rotation;
  e.rotation_deg = estimate.angularDistance(truth) * 180.0 / M_PI;
  return e;
}

// The first frame after initialisation has no velocity yet and goes through
// the reference keyframe; from the next on the constant-velocity model
// tracks the smooth arc. The poses match the truth up to one similarity
// (the map's scale and frame): 1 cm RMSE on a 0.29 m stretch, half what a
// pixel subtends at the 5 m wall (1.9 cm), where a tracker that stood still
// would be off by about 8 cm; rotations relative to the first frame within
// 0.5 degrees (2 px at the image edge).
TEST(Tracker, SmoothFramesAfterInitialisationFollowTheConstantVelocityModel) {
  size_t next = 0;
  std::vector<TrackResult> results;
  Poses poses;
  const std::unique_ptr<TrackerRun> run = Initialised(21, &next, &results, &poses);
  ASSERT_TRUE(run) << "not initialised within 80 frames";
  for (size_t n = 0; n < results.size(); ++n) {
    EXPECT_EQ(results[n].state, TrackingState::kOk) << n;
    EXPECT_FALSE(results[n].relocalised) << n;
    EXPECT_EQ(results[n].by_motion_model, n > 0) << n;
    EXPECT_TRUE(results[n].new_keyframes.empty()) << n;
  }
  const AteResult ate = ComputeAte(poses.estimate, poses.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  const double path_m = (poses.truth.back().world_from_cam.translation -
                         poses.truth.front().world_from_cam.translation)
                            .norm();
  std::printf(
      "initialised at frame %zu; %zu frames over %.2f m: ATE RMSE %.4f m, "
      "max %.4f m\n",
      next - results.size() - 1, results.size(), path_m, ate.resultant.rmse,
      ate.resultant.max);
  EXPECT_GT(path_m, 0.2);
  EXPECT_LT(ate.resultant.rmse, 0.01);
  for (size_t n = 0; n < results.size(); ++n) {
    const PoseError e = ErrorOf(results[n], poses.truth[n].world_from_cam,
                                ate.truth_from_estimate, poses);
    EXPECT_LT(e.rotation_deg, 0.5) << n;
  }
}

// A sudden 14 degree pan moves every point about 65 px, beyond the motion
// model's widened window (2 x 15 px at level 0, up to 62 px at level 4):
// the model finds too few matches and the frame is tracked through the
// reference keyframe (bag-of-words matching, no window), from the last pose.
// Back on the arc, the velocity the jump left is wrong twice (it predicts a
// further pan, then the undoing of one), and the model takes over again on
// the third frame. Every position within 2 cm of the truth under the
// similarity of the frames before the jump (a pixel at the wall's depth),
// every rotation relative to the first of them within 0.5 degrees.
TEST(Tracker, AJumpThatBreaksConstantVelocityIsTrackedThroughTheReferenceKeyframe) {
  const Flight& flight = TheFlight();
  size_t k = 0;
  std::vector<TrackResult> before;
  Poses poses;
  const std::unique_ptr<TrackerRun> run = Initialised(8, &k, &before, &poses);
  ASSERT_TRUE(run) << "not initialised within 80 frames";
  ASSERT_TRUE(before.back().by_motion_model);
  const AteResult ate = ComputeAte(poses.estimate, poses.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;

  const Rigid3d& last = flight.truth[k - 1].world_from_cam;
  std::vector<Rigid3d> frames = {Rigid3d(
      last.rotation * Eigen::AngleAxisd(14.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()),
      last.translation)};
  for (size_t n = 0; n < 3; ++n) frames.push_back(flight.truth[k + n].world_from_cam);
  for (size_t n = 0; n < frames.size(); ++n) {
    const TrackResult r = run->Track(frames[n], k + n);
    const PoseError e = ErrorOf(r, frames[n], ate.truth_from_estimate, poses);
    std::printf(
        "after the pan, frame %zu: %s, motion model %d, %d inliers, error %.4f m "
        "%.3f deg\n",
        n, TrackingStateName(r.state), r.by_motion_model, r.inliers, e.position_m,
        e.rotation_deg);
    EXPECT_EQ(r.state, TrackingState::kOk) << n;
    EXPECT_FALSE(r.relocalised) << n;
    EXPECT_EQ(r.by_motion_model, n == 3) << n;
    EXPECT_LT(e.position_m, 0.02) << n;
    EXPECT_LT(e.rotation_deg, 0.5) << n;
  }
}

}  // namespace
}  // namespace ptisim::slam
