#include "slam/mapping/local_mapper.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "slam/core/check.h"
#include "slam/geometry/triangulation.h"

namespace ptisim::slam {
namespace {

// Smallest distance to the origin of a local BA scale anchor, map units.
constexpr double kMinAnchorDistance = 1e-2;

}  // namespace
bool LocalMapper::Options::Check() const {
  return triangulation_neighbours > 0 && fusion_neighbours > 0 &&
         min_baseline_ratio >= 0 && redundancy_ratio > 0 && redundancy_ratio <= 1 &&
         redundancy_observers > 0 && cull_min_age >= 0 &&
         scale_anchor_min_keyframes >= 0 && ba.Check();
}

LocalMapper::LocalMapper(const Camera& camera, const Options& options, Map* map,
                         KeyframeDatabase* database)
    : camera_(camera),
      options_(options),
      matcher_(camera, map->pyramid(), OrbMatcher::Options{0.6, false}),
      map_(map),
      database_(database) {
  PTISIM_CHECK(options_.Check());
}

LocalMapper::Result LocalMapper::Process(KeyframeId id, bool more_queued) {
  const Stopwatch stopwatch;
  Result result;
  result.keyframe = id;
  {
    auto lock = map_->Lock();
    if (map_->keyframe(id) == nullptr) return result;
    BindKeyframe(id);
    result.culled_points = CullRecentPoints(id);
    result.new_points = TriangulateNewPoints(id);
    if (!more_queued) result.fused_points = FuseWithNeighbours(id);
  }
  if (!more_queued && map_->KeyframeCount() > 2) {
    const Stopwatch ba_stopwatch;
    result.ran_ba = LocalBundleAdjustment(id, &result.scale_anchored);
    result.ba_ms = ba_stopwatch.ElapsedMs();
  }
  {
    auto lock = map_->Lock();
    if (map_->keyframe(id) != nullptr)
      result.culled_keyframes = CullRedundantKeyframes(id);
  }
  result.total_ms = stopwatch.ElapsedMs();
  return result;
}

void LocalMapper::BindKeyframe(KeyframeId id) {
  Keyframe* kf = map_->keyframe(id);
  for (size_t i = 0; i < kf->points.size(); ++i) {
    const PointId pid = kf->points[i];
    if (pid == kNoId) continue;
    MapPoint* p = map_->point(pid);
    if (p == nullptr) {
      kf->points[i] = kNoId;
      continue;
    }
    if (p->observations.count(id) == 0) {
      kf->points[i] = kNoId;  // AddObservation sets it back
      map_->AddObservation(pid, id, static_cast<int>(i));
      map_->UpdatePointStatistics(pid);
    } else if (p->observations.at(id) != static_cast<int>(i)) {
      kf->points[i] = kNoId;
    } else {
      // Created with this keyframe (initialisation): watch it as recent.
      recent_points_.push_back(pid);
    }
  }
  map_->UpdateConnections(id);
}

int LocalMapper::CullRecentPoints(KeyframeId current) {
  // ORB-SLAM's MapPointCulling: a recent point must be found in at least a
  // quarter of the frames that should see it, and keep >= 2 views (mono)
  // after two more keyframes; after three it is no longer watched.
  int culled = 0;
  for (auto it = recent_points_.begin(); it != recent_points_.end();) {
    MapPoint* p = map_->point(*it);
    if (p == nullptr) {
      it = recent_points_.erase(it);
      continue;
    }
    const uint64_t age = current - p->first_keyframe;
    if (p->FoundRatio() < 0.25 || (age >= 2 && p->observations.size() <= 2)) {
      map_->ErasePoint(*it);
      ++culled;
      it = recent_points_.erase(it);
    } else if (age >= 3) {
      it = recent_points_.erase(it);
    } else {
      ++it;
    }
  }
  return culled;
}

int LocalMapper::TriangulateNewPoints(KeyframeId current) {
  const Keyframe* kf1 = map_->keyframe(current);
  const ScalePyramid& pyramid = map_->pyramid();
  const Eigen::Vector3d center1 = kf1->Center();
  const Eigen::Matrix3d k_inv = camera_.K().inverse();
  const double ratio_factor = 1.5 * pyramid.factor;
  int created = 0;
  for (KeyframeId neighbour : kf1->BestCovisible(options_.triangulation_neighbours)) {
    const Keyframe* kf2 = map_->keyframe(neighbour);
    if (kf2 == nullptr) continue;
    const Eigen::Vector3d center2 = kf2->Center();
    const double median_depth = kf2->MedianDepth(*map_);
    if (median_depth <= 0 ||
        (center2 - center1).norm() / median_depth < options_.min_baseline_ratio) {
      continue;
    }
    for (const auto& [i1, i2] : matcher_.SearchForTriangulation(*kf1, *kf2)) {
      const Eigen::Vector2d& x1 = kf1->features.pixels[static_cast<size_t>(i1)];
      const Eigen::Vector2d& x2 = kf2->features.pixels[static_cast<size_t>(i2)];
      const Eigen::Vector3d ray1 = k_inv * x1.homogeneous();
      const Eigen::Vector3d ray2 = k_inv * x2.homogeneous();
      const Eigen::Vector3d dir1 = kf1->cam_from_world.rotation.conjugate() * ray1;
      const Eigen::Vector3d dir2 = kf2->cam_from_world.rotation.conjugate() * ray2;
      const double cos_parallax = dir1.dot(dir2) / (dir1.norm() * dir2.norm());
      if (cos_parallax <= 0 || cos_parallax >= 0.9998) continue;
      const auto point =
          TriangulatePoint(kf1->cam_from_world, kf2->cam_from_world, ray1, ray2);
      if (!point) continue;
      const int level1 = kf1->features.level(i1), level2 = kf2->features.level(i2);
      if (!CheckTwoViewPoint(camera_, kf1->cam_from_world, kf2->cam_from_world, *point,
                             x1, x2, pyramid.sigma2[level1], pyramid.sigma2[level2])) {
        continue;
      }
      // Scale consistency: the distance ratio must agree with the octaves.
      const double dist1 = (*point - center1).norm(), dist2 = (*point - center2).norm();
      if (dist1 == 0 || dist2 == 0) continue;
      const double ratio_dist = dist2 / dist1;
      const double ratio_octave = pyramid.scale[level1] / pyramid.scale[level2];
      if (ratio_dist * ratio_factor < ratio_octave ||
          ratio_dist > ratio_octave * ratio_factor)
        continue;
      MapPoint& p = map_->AddPoint(*point, current);
      map_->AddObservation(p.id, current, i1);
      map_->AddObservation(p.id, neighbour, i2);
      map_->UpdatePointStatistics(p.id);
      recent_points_.push_back(p.id);
      ++created;
    }
  }
  return created;
}

int LocalMapper::FuseWithNeighbours(KeyframeId current) {
  // First and second ring of covisible keyframes (ORB-SLAM's SearchInNeighbors).
  const Keyframe* kf = map_->keyframe(current);
  std::set<KeyframeId> targets;
  for (KeyframeId n : kf->BestCovisible(options_.fusion_neighbours)) {
    targets.insert(n);
    if (const Keyframe* nk = map_->keyframe(n)) {
      for (KeyframeId n2 : nk->BestCovisible(5)) {
        if (n2 != current) targets.insert(n2);
      }
    }
  }
  int fused = 0;
  auto points_of = [&](KeyframeId id) {
    std::vector<PointId> points;
    if (const Keyframe* k = map_->keyframe(id)) {
      for (PointId p : k->points) {
        if (p != kNoId && map_->point(p) != nullptr) points.push_back(p);
      }
    }
    return points;
  };
  for (KeyframeId target : targets) {
    if (map_->keyframe(target) == nullptr) continue;
    fused += matcher_.Fuse(map_, target, points_of(current), 3.0);
  }
  std::vector<PointId> candidates;
  std::set<PointId> seen;
  for (KeyframeId target : targets) {
    for (PointId p : points_of(target)) {
      if (seen.insert(p).second) candidates.push_back(p);
    }
  }
  fused += matcher_.Fuse(map_, current, candidates, 3.0);
  for (PointId p : points_of(current)) map_->UpdatePointStatistics(p);
  map_->UpdateConnections(current);
  return fused;
}

bool LocalMapper::LocalBundleAdjustment(KeyframeId current, bool* scale_anchored) {
  // Copy the local problem out under the lock, solve unlocked, write back if
  // no loop closure moved the map meanwhile.
  LocalProblem local;
  {
    auto lock = map_->Lock();
    if (!CopyLocalProblem(current, &local)) return false;
  }
  if (local.problem.observations.empty()) return false;
  const BaSummary summary = BundleAdjust(options_.ba, camera_, &local.problem);
  auto lock = map_->Lock();
  if (map_->generation() != local.generation) return false;
  *scale_anchored = local.problem.scale_anchor >= 0;
  WriteBack(local, summary);
  return true;
}

bool LocalMapper::CopyLocalProblem(KeyframeId current, LocalProblem* local) const {
  const Keyframe* kf = map_->keyframe(current);
  if (kf == nullptr) return false;
  BaProblem& problem = local->problem;
  std::vector<KeyframeId>& camera_ids = local->camera_ids;
  local->generation = map_->generation();
  std::map<KeyframeId, int> camera_index;
  auto add_camera = [&](KeyframeId id, bool fixed) {
    camera_index[id] = static_cast<int>(camera_ids.size());
    camera_ids.push_back(id);
    const Keyframe* k = map_->keyframe(id);
    problem.cam_from_world.push_back(k->cam_from_world);
    problem.camera_fixed.push_back(fixed || k->fixed);
  };
  add_camera(current, false);
  for (KeyframeId n : kf->BestCovisible(-1)) {
    if (map_->keyframe(n) != nullptr) add_camera(n, false);
  }
  // Sorted and unique (a vector: cheaper than a tree of thousands of nodes).
  std::vector<PointId> points;
  for (KeyframeId id : std::vector<KeyframeId>(camera_ids)) {
    for (PointId p : map_->keyframe(id)->points) {
      if (p != kNoId && map_->point(p) != nullptr) points.push_back(p);
    }
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  // Keyframes that see local points but are not local are held fixed.
  for (PointId pid : points) {
    for (const auto& [obs_kf, index] : map_->point(pid)->observations) {
      if (camera_index.count(obs_kf) == 0) add_camera(obs_kf, true);
    }
  }
  AnchorScale(local);
  for (PointId pid : points) {
    const MapPoint* p = map_->point(pid);
    const int index = static_cast<int>(local->point_ids.size());
    local->point_ids.push_back(pid);
    problem.points_world.push_back(p->position);
    for (const auto& [obs_kf, kp] : p->observations) {
      const Keyframe* k = map_->keyframe(obs_kf);
      problem.observations.push_back({camera_index.at(obs_kf), index,
                                      k->features.pixels[static_cast<size_t>(kp)],
                                      map_->pyramid().inv_sigma2[k->features.level(kp)]});
    }
  }
  return true;
}

// When the only fixed keyframe is the map's first (at the origin), no
// keyframe outside the window sees its points (in practice the window
// is the whole map), and it can shrink or grow as a whole. The oldest
// free keyframe other than the new one then keeps its distance to the
// origin, which fixes only that scale freedom: the anchored and free
// solutions have the same reprojection RMS (within 1e-4 px over 123
// such BAs of the checkpoint plan), but free, the anchor keyframe's
// distance to the origin fell by 43 % over that plan's first 125
// keyframes (4 % over keyframes 50-125). Anchoring from 30 keyframes on
// took its ATE from 0.435 to 0.218 m (from 26 on: 0.199 m, 34: 0.302 m,
// 40: 0.429 m); anchoring young maps as well (from 1: 0.217 m there)
// was worse under rapid rotation and for the orbit's geo error (README,
// "The scale anchor").
void LocalMapper::AnchorScale(LocalProblem* local) const {
  BaProblem& problem = local->problem;
  const std::vector<KeyframeId>& camera_ids = local->camera_ids;
  size_t fixed_count = 0, fixed_index = 0;
  for (size_t c = 0; c < camera_ids.size(); ++c) {
    if (!problem.camera_fixed[c]) continue;
    ++fixed_count;
    fixed_index = c;
  }
  if (fixed_count == 0) {
    fixed_index = camera_ids.size() - 1;
    problem.camera_fixed[fixed_index] = true;
    fixed_count = 1;
  }
  const int min_keyframes = options_.scale_anchor_min_keyframes;
  if (min_keyframes <= 0 || camera_ids.size() < static_cast<size_t>(min_keyframes) ||
      fixed_count != 1 || !map_->keyframe(camera_ids[fixed_index])->fixed)
    return;
  for (size_t c = 1; c < camera_ids.size(); ++c) {
    // A keyframe almost at the origin would hold nothing (the first
    // keyframe's median depth is 1 map unit).
    if (problem.camera_fixed[c] ||
        problem.cam_from_world[c].translation.norm() < kMinAnchorDistance)
      continue;
    if (problem.scale_anchor < 0 ||
        camera_ids[c] < camera_ids[static_cast<size_t>(problem.scale_anchor)])
      problem.scale_anchor = static_cast<int>(c);
  }
}

void LocalMapper::WriteBack(const LocalProblem& local, const BaSummary& summary) {
  const BaProblem& problem = local.problem;
  for (size_t c = 0; c < local.camera_ids.size(); ++c) {
    if (problem.camera_fixed[c]) continue;
    if (Keyframe* k = map_->keyframe(local.camera_ids[c]))
      k->cam_from_world = problem.cam_from_world[c];
  }
  for (size_t o = 0; o < problem.observations.size(); ++o) {
    if (summary.inlier[o]) continue;
    const BaObservation& obs = problem.observations[o];
    map_->EraseObservation(local.point_ids[static_cast<size_t>(obs.point)],
                           local.camera_ids[static_cast<size_t>(obs.camera)]);
  }
  for (size_t k = 0; k < local.point_ids.size(); ++k) {
    if (MapPoint* p = map_->point(local.point_ids[k])) {
      p->position = problem.points_world[k];
      map_->UpdatePointStatistics(local.point_ids[k]);
    }
  }
}

int LocalMapper::CullRedundantKeyframes(KeyframeId current) {
  // ORB-SLAM's KeyFrameCulling: a keyframe whose points are 90 % seen by at
  // least three other keyframes at the same or a finer scale is redundant.
  int culled = 0;
  for (KeyframeId id : map_->keyframe(current)->BestCovisible(-1)) {
    const Keyframe* kf = map_->keyframe(id);
    if (kf == nullptr || kf->fixed || id == current) continue;
    // Young keyframes are kept until their points could gather views.
    if (id + static_cast<KeyframeId>(options_.cull_min_age) > current) continue;
    int with_points = 0, redundant = 0;
    for (size_t i = 0; i < kf->points.size(); ++i) {
      const MapPoint* p = kf->points[i] == kNoId ? nullptr : map_->point(kf->points[i]);
      if (p == nullptr) continue;
      ++with_points;
      if (static_cast<int>(p->observations.size()) <= options_.redundancy_observers)
        continue;
      const int level = kf->features.level(static_cast<int>(i));
      int observers = 0;
      for (const auto& [other, index] : p->observations) {
        if (other == id) continue;
        const Keyframe* o = map_->keyframe(other);
        if (o != nullptr && o->features.level(index) <= level + 1) ++observers;
        if (observers >= options_.redundancy_observers) break;
      }
      if (observers >= options_.redundancy_observers) ++redundant;
    }
    if (with_points > 0 && redundant > options_.redundancy_ratio * with_points) {
      if (database_ != nullptr && database_->Contains(id))
        database_->Erase(id, kf->features.bow);
      map_->EraseKeyframe(id);
      ++culled;
    }
  }
  return culled;
}

}  // namespace ptisim::slam
