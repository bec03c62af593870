// LoopCloser on a map built from the synthetic world (tests/slam/testing): a
// camera spirals once and a sixth round a textured tower in a textured room.
// Its keyframes are real ORB features of rendered images; the points are the
// ray-cast surface points under them, associated across keyframes through
// their true positions (a perfect tracker), so a point seen on the first lap
// and again on the second is two map points, as in a map that drifted. The
// map is built in a drifted world: a known Sim(3) drift grows along the lap
// and moves every keyframe and every point it creates. Fed to the loop closer
// keyframe by keyframe, as local mapping would, the second lap must be
// recognised as the first and the drift taken out.

#include "slam/loop/loop_closer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "slam/eval/trajectory_error.h"
#include "slam/frontend/orb_extractor.h"
#include "slam/optim/sim3_lie.h"
#include "tests/slam/testing/textured_world.h"

namespace ptisim::slam {
namespace {

constexpr double kStepDeg = 10.0;  // azimuth between keyframes
constexpr int kLapKeyframes = 36;  // one lap
constexpr int kKeyframes = 42;     // the lap and 60 degrees more
// Keyframes before this have no drift; from it to the end of the lap the
// drift grows linearly in sim(3), then stays (the second lap is rigid).
constexpr int kDriftStart = 6;

// A 1 x 1 x 2.5 m tower in the middle of a 10 x 10 m room (walls 4 m high).
synthetic::TexturedWorld TowerScene() {
  synthetic::TexturedWorld::Options options;
  options.seed = 3;
  synthetic::TexturedWorld world(options);
  world.AddBox({0.0, 0.0, 1.25}, {1.0, 1.0, 2.5});
  world.AddQuad({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, 0, 0.85);  // floor
  world.AddQuad({-5, 5, 0}, {10, 0, 0}, {0, 0, 4});             // north wall
  world.AddQuad({-5, -5, 0}, {10, 0, 0}, {0, 0, 4}, 0, 0.9);    // south wall
  world.AddQuad({5, -5, 0}, {0, 10, 0}, {0, 0, 4}, 0, 0.95);    // east wall
  world.AddQuad({-5, -5, 0}, {0, 10, 0}, {0, 0, 4}, 0, 0.8);    // west wall
  return world;
}

// world_from_cam of keyframe k: 3 m from the tower's axis, looking at it,
// rising 0.4 m over the flight so that the second lap sees the first's
// places from other poses.
Rigid3d TruePose(int k) {
  const double azimuth = k * kStepDeg * M_PI / 180.0;
  const Eigen::Vector3d eye(3.0 * std::cos(azimuth), 3.0 * std::sin(azimuth),
                            1.2 + 0.4 * k / kKeyframes);
  return LookAt(eye, {0.0, 0.0, 1.0});
}

// The drift of the map at keyframe k (drifted_from_true): 8 % scale, 4
// degrees of yaw and 16 cm of translation by the end of the lap, about 0.4 m
// at the camera.
Sim3d Drift(int k) {
  const double f = std::clamp(
      static_cast<double>(k - kDriftStart) / (kLapKeyframes - kDriftStart), 0.0, 1.0);
  Vector7d xi;
  xi << 0.0, 0.0, 4.0 * M_PI / 180.0, 0.10, -0.12, 0.05, std::log(1.08);
  return Sim3Exp(f * xi);
}

// What a keyframe's image gives: features with their bag of words, and the
// true surface point under every keypoint.
struct View {
  Features features;
  std::vector<std::optional<Eigen::Vector3d>> hit_world;
};

// A world point followed over consecutive keyframes: (keyframe, keypoint).
struct Track {
  Eigen::Vector3d position_world;  // true, from its first keypoint
  std::vector<std::pair<int, int>> observations;
};

struct Flight {
  Camera camera = synthetic::SmallCamera();
  std::shared_ptr<const Vocabulary> vocabulary;
  std::vector<View> views;
  std::vector<Track> tracks;
};

std::vector<std::optional<Eigen::Vector3d>> SurfacePoints(
    const synthetic::TexturedWorld& world, const Camera& camera,
    const Rigid3d& world_from_cam, const Features& features) {
  std::vector<std::optional<Eigen::Vector3d>> hits;
  for (const Eigen::Vector2d& pixel : features.pixels) {
    const Eigen::Vector3d ray =
        world_from_cam.rotation * camera.CamFromImg(pixel).normalized();
    const std::optional<synthetic::RayHit> hit =
        world.CastRay(world_from_cam.translation, ray);
    if (hit)
      hits.push_back(world_from_cam.translation + hit->distance_m * ray);
    else
      hits.push_back(std::nullopt);
  }
  return hits;
}

// The perfect tracker: tracks seen in the last three keyframes are projected
// into keyframe k with its true pose and take the closest keypoint in
// appearance within 3 px whose own surface point is the same (not occluded,
// 3 % in depth); keypoints left over start tracks.
void ExtendTracks(const Flight& flight, int k, std::vector<Track>* tracks) {
  const View& view = flight.views[static_cast<size_t>(k)];
  const Rigid3d cam_from_world = TruePose(k).Inverse();
  std::vector<int> track_of(view.hit_world.size(), -1);
  std::vector<int> distance_of(view.hit_world.size(), 256);
  for (size_t t = 0; t < tracks->size(); ++t) {
    const Track& track = (*tracks)[t];
    if (track.observations.back().first < k - 3) continue;
    const Eigen::Vector3d p_cam = cam_from_world * track.position_world;
    const std::optional<Eigen::Vector2d> pixel = ProjectUndistorted(flight.camera, p_cam);
    if (!pixel) continue;
    const auto& [first_k, first_i] = track.observations.front();
    const cv::Mat& first_descriptors =
        flight.views[static_cast<size_t>(first_k)].features.descriptors;
    int best = -1, best_distance = kMatchThresholdHigh;
    for (int i : view.features.grid.InRadius(*pixel, 3.0)) {
      const std::optional<Eigen::Vector3d>& hit = view.hit_world[static_cast<size_t>(i)];
      if (!hit || std::abs((cam_from_world * *hit).z() - p_cam.z()) > 0.03 * p_cam.z())
        continue;
      const int d =
          DescriptorDistance(first_descriptors, first_i, view.features.descriptors, i);
      if (d < best_distance) {
        best = i;
        best_distance = d;
      }
    }
    if (best < 0 || best_distance >= distance_of[static_cast<size_t>(best)]) continue;
    track_of[static_cast<size_t>(best)] = static_cast<int>(t);
    distance_of[static_cast<size_t>(best)] = best_distance;
  }
  for (size_t i = 0; i < track_of.size(); ++i) {
    if (track_of[i] >= 0) {
      (*tracks)[static_cast<size_t>(track_of[i])].observations.push_back(
          {k, static_cast<int>(i)});
    } else if (view.hit_world[i]) {
      tracks->push_back({*view.hit_world[i], {{k, static_cast<int>(i)}}});
    }
  }
}

const Flight& TheFlight() {
  static const Flight flight = [] {
    Flight f;
    f.vocabulary = std::make_shared<const Vocabulary>(
        Vocabulary::Load("assets/vocabulary/orb_vocabulary.bin"));
    const synthetic::TexturedWorld world = TowerScene();
    const OrbExtractor extractor{OrbExtractor::Options{}};
    for (int k = 0; k < kKeyframes; ++k) {
      const Rigid3d world_from_cam = TruePose(k);
      OrbFeatures orb = extractor.Extract(world.RenderGray(f.camera, world_from_cam));
      View view;
      view.features = Features::From(std::move(orb.keypoints), std::move(orb.descriptors),
                                     f.camera, ImageBounds::Of(f.camera));
      f.vocabulary->Transform(view.features.descriptors, &view.features.bow,
                              &view.features.feature_vector);
      view.hit_world = SurfacePoints(world, f.camera, world_from_cam, view.features);
      f.views.push_back(std::move(view));
      ExtendTracks(f, k, &f.tracks);
    }
    return f;
  }();
  return flight;
}

// The rigid pose of a similarity cam_from_world: the same projections.
Rigid3d ToRigid(const Sim3d& s) { return Rigid3d(s.rotation, s.translation / s.scale); }

// The drifted map, grown keyframe by keyframe as tracking and local mapping
// would: a track becomes a point when its second keyframe comes, placed by
// the drift of its first.
class DriftedMap {
 public:
  explicit DriftedMap(const Flight& flight) : flight_(flight) {}

  Map& map() { return map_; }
  KeyframeId id(int k) const { return ids_[static_cast<size_t>(k)]; }

  void AddKeyframe(int k) {
    const View& view = flight_.views[static_cast<size_t>(k)];
    Keyframe kf;
    kf.frame_index = static_cast<uint64_t>(k);
    kf.t_ns = k * kNsPerSecond;
    kf.features = view.features;
    kf.points.assign(view.hit_world.size(), kNoId);
    kf.fixed = k == 0;
    const Sim3d true_cam_from_world(1.0, TruePose(k).Inverse().rotation,
                                    TruePose(k).Inverse().translation);
    kf.cam_from_world = ToRigid(true_cam_from_world * Drift(k).Inverse());
    ids_.push_back(map_.AddKeyframe(std::move(kf)).id);
    for (size_t t = 0; t < flight_.tracks.size(); ++t) {
      const std::vector<std::pair<int, int>>& obs = flight_.tracks[t].observations;
      for (size_t n = 1; n < obs.size(); ++n) {
        if (obs[n].first != k) continue;
        PointId point = kNoId;
        if (n == 1) {
          point = map_.AddPoint(Drift(obs[0].first) * flight_.tracks[t].position_world,
                                id(obs[0].first))
                      .id;
          map_.AddObservation(point, id(obs[0].first), obs[0].second);
        } else {
          point = PointSeenBefore(obs, n);
        }
        if (point == kNoId) continue;
        map_.AddObservation(point, id(k), obs[n].second);
        map_.UpdatePointStatistics(point);
      }
    }
    map_.UpdateConnections(id(k));
  }

  // The point the track's keypoints before the n-th see now (a loop closure
  // may have fused theirs into another), or kNoId.
  PointId PointSeenBefore(const std::vector<std::pair<int, int>>& obs, size_t n) const {
    for (size_t m = 0; m < n; ++m) {
      const PointId p =
          map_.keyframe(id(obs[m].first))->points[static_cast<size_t>(obs[m].second)];
      if (p != kNoId) return p;
    }
    return kNoId;
  }

  // The keyframes' poses (world_from_cam) and the true ones, stamped.
  std::vector<StampedPose> Trajectory() const {
    std::vector<StampedPose> poses;
    for (size_t k = 0; k < ids_.size(); ++k)
      poses.push_back({map_.keyframe(ids_[k])->t_ns,
                       map_.keyframe(ids_[k])->cam_from_world.Inverse()});
    return poses;
  }
  std::vector<StampedPose> TrueTrajectory() const {
    std::vector<StampedPose> poses;
    for (size_t k = 0; k < ids_.size(); ++k)
      poses.push_back({map_.keyframe(ids_[k])->t_ns, TruePose(static_cast<int>(k))});
    return poses;
  }

  // Distance from keyframe k's camera centre to the true one, metres.
  double CentreErrorM(int k) const {
    return (map_.keyframe(id(k))->Center() - TruePose(k).translation).norm();
  }

 private:
  const Flight& flight_;
  Map map_{ScalePyramid::Make(8, 1.2)};
  std::vector<KeyframeId> ids_;
};

// The loop closer fed keyframes 0, 1, ... of the drifted flight until it
// closes a loop or `keyframes` were given. It stops there: the keyframes
// after a closure would be tracked in the corrected map, not the drifted one.
struct LoopRun {
  int closed_at = -1;                  // keyframe index, -1: none
  LoopCloser::Result closure;          // its result
  std::vector<bool> candidate;         // per keyframe given
  std::vector<StampedPose> drifted;    // keyframe poses before the closure
  std::vector<double> error_before_m;  // centre error per keyframe, as drifted
  std::vector<double> error_after_m;   // and after the closure
  int loops_closed = 0;
  AteResult ate_before, ate_after;  // of the keyframes, Sim(3)-aligned
};

LoopRun FlyUntilLoopClosed(int keyframes, bool global_ba) {
  const Flight& flight = TheFlight();
  DriftedMap drifted(flight);
  KeyframeDatabase database;
  LoopCloser::Options options;
  options.global_ba = global_ba;
  LoopCloser closer(flight.camera, options, &database, &drifted.map());
  LoopRun run;
  for (int k = 0; k < keyframes && run.closed_at < 0; ++k) {
    drifted.AddKeyframe(k);
    run.drifted.push_back(drifted.Trajectory().back());
    const LoopCloser::Result r = closer.Process(drifted.id(k));
    run.candidate.push_back(r.candidate);
    if (r.closed) {
      run.closed_at = k;
      run.closure = r;
    }
  }
  for (size_t k = 0; k < run.candidate.size(); ++k) {
    run.error_before_m.push_back(
        (Drift(static_cast<int>(k)) * TruePose(static_cast<int>(k)).translation -
         TruePose(static_cast<int>(k)).translation)
            .norm());
    run.error_after_m.push_back(drifted.CentreErrorM(static_cast<int>(k)));
  }
  run.loops_closed = closer.loops_closed();
  run.ate_before = ComputeAte(run.drifted, drifted.TrueTrajectory(), Alignment::kSim3);
  run.ate_after =
      ComputeAte(drifted.Trajectory(), drifted.TrueTrajectory(), Alignment::kSim3);
  return run;
}

void Print(const char* name, const LoopRun& run) {
  std::printf(
      "%s: closed at keyframe %d (loop keyframe id %d, %d matches, scale %.4f, %.0f ms); "
      "centre error %.3f m before, %.3f m after; Sim(3)-aligned ATE %.4f -> %.4f m\n",
      name, run.closed_at, static_cast<int>(run.closure.loop_keyframe),
      run.closure.loop_matches, run.closure.scale, run.closure.ms,
      *std::max_element(run.error_before_m.begin(), run.error_before_m.end()),
      *std::max_element(run.error_after_m.begin(), run.error_after_m.end()),
      run.ate_before.resultant.rmse, run.ate_after.resultant.rmse);
}

// The closure itself: found when the camera is back within 60 degrees of its
// start, against a keyframe of the first 60 degrees (no drift there, so the
// corrected map is in the true frame), through a similarity whose scale is
// the drift's. Tolerance: 1 % of scale, a seventh of the 7.4 % drift measured;
// the Sim(3) is fitted to a hundred-odd ray-cast points whose pixels the
// detector places to about a pixel.
void ExpectTheLoopClosedAtTheStart(const LoopRun& run) {
  ASSERT_EQ(run.loops_closed, 1);
  EXPECT_GE(run.closed_at, kLapKeyframes - 6);
  EXPECT_LE(run.closure.loop_keyframe, static_cast<KeyframeId>(kDriftStart));
  EXPECT_NEAR(run.closure.scale / Drift(run.closed_at).scale, 1.0, 0.01);
}

TEST(LoopCloser, ALoopWithAKnownSim3DriftIsDetectedAndCorrected) {
  const LoopRun run = FlyUntilLoopClosed(kKeyframes, /*global_ba=*/false);
  Print("pose graph", run);
  ExpectTheLoopClosedAtTheStart(run);
  const double drift_m =
      *std::max_element(run.error_before_m.begin(), run.error_before_m.end());
  ASSERT_GT(drift_m, 0.35);  // the drift is there to be removed
  // The closing keyframe is corrected by the loop's similarity itself: to a
  // tenth of its drift. The essential graph then spreads the correction over
  // the lap from relative poses that all carry some of the drift, so it
  // cannot remove it exactly mid-lap, and how much it leaves there depends
  // on which start keyframe the loop closes against (gcc: keyframe 4, worst
  // 0.088 m; clang, in the sanitizer build: keyframe 3, worst 0.115 m, of
  // 0.41 m). So: every keyframe within half the largest drift (a graph that
  // did nothing would leave it all), and the map's shape, what the graph is
  // for, three times nearer the truth (aligned ATE: 6.1x and 5.2x nearer
  // with the two compilers).
  const size_t closed = static_cast<size_t>(run.closed_at);
  EXPECT_LT(run.error_after_m[closed], 0.1 * run.error_before_m[closed]);
  for (size_t k = 0; k < run.error_after_m.size(); ++k)
    EXPECT_LT(run.error_after_m[k], 0.5 * drift_m) << "keyframe " << k;
  ASSERT_TRUE(run.ate_before.ok() && run.ate_after.ok());
  EXPECT_LT(run.ate_after.resultant.rmse, run.ate_before.resultant.rmse / 3.0);
}

TEST(LoopCloser, GlobalBundleAdjustmentAfterTheClosureRestoresTheTrueShape) {
  const LoopRun run = FlyUntilLoopClosed(kKeyframes, /*global_ba=*/true);
  Print("with global BA", run);
  ExpectTheLoopClosedAtTheStart(run);
  // The observations are true geometry (detected keypoints of rendered
  // images), so once the loop's duplicates are fused the bundle adjustment
  // brings the keyframes back to the true trajectory's shape, up to the
  // monocular gauge (one fixed keyframe leaves the scale free): the aligned
  // error a fifth of the drifted map's, and under 2 cm, a pixel's worth at
  // the 5 m mean depth (1.9 cm).
  ASSERT_TRUE(run.ate_before.ok() && run.ate_after.ok());
  EXPECT_LT(run.ate_after.resultant.rmse, 0.2 * run.ate_before.resultant.rmse);
  EXPECT_LT(run.ate_after.resultant.max, 0.02);
}

// The same flight stopped 100 degrees short of its start: place recognition
// proposes candidates (so the rejection is exercised), none of which passes
// the Sim(3) and loop-match checks.
TEST(LoopCloser, NoLoopIsClosedWhenThePathDoesNotComeBack) {
  const LoopRun run = FlyUntilLoopClosed(kLapKeyframes - 10, true);
  EXPECT_EQ(run.loops_closed, 0);
  EXPECT_EQ(run.closed_at, -1);
  EXPECT_GT(std::count(run.candidate.begin(), run.candidate.end(), true), 0);
}

}  // namespace
}  // namespace ptisim::slam
