#include "slam/loop/loop_closer.h"

#include <algorithm>
#include <map>

#include "slam/core/check.h"
#include "slam/core/random.h"
#include "slam/geometry/sim3_ransac.h"
#include "slam/optim/sim3_optimizer.h"

namespace ptisim::slam {
namespace {

Sim3d ToSim3(const Rigid3d& t) { return Sim3d(1.0, t.rotation, t.translation); }

// The rigid pose of a similarity cam_from_world: the map is rescaled so that
// the camera keeps its rotation and its centre (t / s), as ORB-SLAM does.
Rigid3d ToRigid(const Sim3d& s) { return Rigid3d(s.rotation, s.translation / s.scale); }

}  // namespace

bool LoopCloser::Options::Check() const {
  return min_keyframes_since_loop >= 0 && consistency >= 1 && min_bow_matches >= 3 &&
         min_sim3_inliers >= 3 && min_loop_matches >= min_sim3_inliers &&
         essential_min_weight > 0 && pose_graph.Check();
}

LoopCloser::LoopCloser(const Camera& camera, const Options& options,
                       KeyframeDatabase* database, Map* map)
    : camera_(camera),
      options_(options),
      matcher_(camera, map->pyramid(), OrbMatcher::Options{0.75, true}),
      database_(database),
      map_(map) {
  PTISIM_CHECK(options_.Check());
}

void LoopCloser::Reset() {
  consistent_groups_.clear();
  merge_groups_.clear();
  last_loop_keyframe_ = kNoId;
  loop_keyframe_ = kNoId;
}

LoopCloser::Result LoopCloser::Process(KeyframeId id,
                                       const std::vector<KeptMap>& inactive) {
  const Stopwatch stopwatch;
  Result result;
  result.keyframe = id;
  bool close = false, merged = false;
  {
    auto lock = map_->Lock();
    const Keyframe* kf = map_->keyframe(id);
    if (kf == nullptr) return result;
    result.t_ns = kf->t_ns;
    const bool detect =
        id >= last_loop_keyframe_ +
                  static_cast<uint64_t>(options_.min_keyframes_since_loop) &&
        map_->KeyframeCount() > static_cast<size_t>(options_.min_keyframes_since_loop);
    const std::vector<KeyframeId> candidates =
        detect ? DetectCandidates(id, *map_, *database_, &consistent_groups_)
               : std::vector<KeyframeId>{};
    if (!database_->Contains(id)) database_->Add(id, kf->features.bow);
    if (!candidates.empty()) {
      result.candidate = true;
      close = ComputeSim3(id, candidates, *map_, &result);
    }
    if (close) {
      CorrectLoop(id);
      result.closed = true;
      ++loops_closed_;
      last_loop_keyframe_ = id;
    } else if (detect) {
      merged = DetectAndMerge(id, inactive, &result);
    }
  }
  if ((close || merged) && options_.global_ba) GlobalBundleAdjustment();
  result.ms = stopwatch.ElapsedMs();
  return result;
}

bool LoopCloser::DetectAndMerge(KeyframeId current, const std::vector<KeptMap>& inactive,
                                Result* result) {
  for (const KeptMap& other : inactive) {
    if (other.map == nullptr || other.map->KeyframeCount() == 0) continue;
    const std::vector<KeyframeId> candidates = DetectCandidates(
        current, *other.map, *other.database, &merge_groups_[other.serial]);
    if (candidates.empty()) continue;
    result->candidate = true;
    if (!ComputeSim3(current, candidates, *other.map, result)) continue;
    // The inactive map moves into the active one's world: its world maps to
    // the current camera through current_from_world_.
    const Keyframe* kf = map_->keyframe(current);
    const Sim3d active_from_inactive =
        ToSim3(kf->cam_from_world).Inverse() * current_from_world_;
    for (const auto& [id, k] : other.map->keyframes()) {
      if (!database_->Contains(id)) database_->Add(id, k.features.bow);
    }
    map_->Absorb(std::move(*other.map), active_from_inactive);
    // Welded as a loop whose correction is already applied.
    current_from_world_ = ToSim3(kf->cam_from_world);
    CorrectLoop(current);
    result->merged_map = other.serial;
    result->active_from_merged = active_from_inactive;
    last_loop_keyframe_ = current;
    merge_groups_.erase(other.serial);
    consistent_groups_.clear();
    return true;
  }
  return false;
}

std::vector<KeyframeId> LoopCloser::DetectCandidates(
    KeyframeId current, const Map& map, const KeyframeDatabase& database,
    std::vector<ConsistentGroup>* groups) const {
  const Keyframe* kf = map_->keyframe(current);
  // The weakest similarity to a covisible keyframe sets the bar a loop
  // candidate must clear.
  const std::vector<KeyframeId> neighbours = kf->BestCovisible(-1);
  double min_score = 1.0;
  for (KeyframeId n : neighbours) {
    if (const Keyframe* nk = map_->keyframe(n)) {
      min_score =
          std::min(min_score, Vocabulary::Score(kf->features.bow, nk->features.bow));
    }
  }
  const std::set<KeyframeId> connected(neighbours.begin(), neighbours.end());
  const std::vector<DatabaseCandidate> found =
      database.Query(kf->features.bow,
                     [&](uint64_t c) { return c == current || connected.count(c) != 0; });
  std::map<KeyframeId, double> score;
  for (const DatabaseCandidate& c : found) {
    if (c.score >= min_score && map.keyframe(c.id) != nullptr) score[c.id] = c.score;
  }
  const std::vector<KeyframeId> selected = GroupByCovisibility(map, score);
  // Consistency: a candidate's group must overlap a group that was also a
  // candidate for the previous keyframes, `consistency` times in a row.
  std::vector<ConsistentGroup> next_groups;
  std::vector<KeyframeId> enough;
  std::vector<bool> previous_used(groups->size(), false);
  for (KeyframeId id : selected) {
    ConsistentGroup group;
    group.keyframes.insert(id);
    for (KeyframeId n : map.keyframe(id)->BestCovisible(-1)) group.keyframes.insert(n);
    bool enough_here = false, consistent_any = false;
    for (size_t g = 0; g < groups->size(); ++g) {
      bool overlap = false;
      for (KeyframeId k : group.keyframes) {
        if ((*groups)[g].keyframes.count(k) != 0) {
          overlap = true;
          break;
        }
      }
      if (!overlap) continue;
      consistent_any = true;
      const int consistency = (*groups)[g].consistency + 1;
      if (!previous_used[g]) {
        next_groups.push_back({group.keyframes, consistency});
        previous_used[g] = true;
      }
      if (consistency >= options_.consistency && !enough_here) {
        enough.push_back(id);
        enough_here = true;
      }
    }
    if (!consistent_any) next_groups.push_back({group.keyframes, 0});
  }
  *groups = std::move(next_groups);
  return enough;
}

bool LoopCloser::ComputeSim3(KeyframeId current,
                             const std::vector<KeyframeId>& candidates,
                             const Map& loop_map, Result* result) {
  const Keyframe* kf = map_->keyframe(current);
  const ScalePyramid& pyramid = map_->pyramid();
  for (KeyframeId candidate : candidates) {
    const Keyframe* loop = loop_map.keyframe(candidate);
    if (loop == nullptr) continue;
    const std::vector<PointId> matched = matcher_.SearchByBow(loop_map, *kf, *loop);
    std::vector<Sim3Match> matches;
    std::vector<int> keypoint_of;
    for (size_t i = 0; i < matched.size(); ++i) {
      const MapPoint* p1 = kf->points[i] == kNoId ? nullptr : map_->point(kf->points[i]);
      const MapPoint* p2 = matched[i] == kNoId ? nullptr : loop_map.point(matched[i]);
      if (p1 == nullptr || p2 == nullptr) continue;
      const int i2 =
          p2->observations.count(candidate) ? p2->observations.at(candidate) : -1;
      if (i2 < 0) continue;
      Sim3Match m;
      m.point1_cam1 = kf->cam_from_world * p1->position;
      m.point2_cam2 = loop->cam_from_world * p2->position;
      m.pixel1 = kf->features.pixels[i];
      m.pixel2 = loop->features.pixels[static_cast<size_t>(i2)];
      m.sigma2_1_px2 = pyramid.sigma2[kf->features.level(static_cast<int>(i))];
      m.sigma2_2_px2 = pyramid.sigma2[loop->features.level(i2)];
      matches.push_back(m);
      keypoint_of.push_back(static_cast<int>(i));
    }
    if (static_cast<int>(matches.size()) < options_.min_bow_matches) continue;
    Sim3RansacOptions ransac;
    ransac.min_inliers = options_.min_sim3_inliers;
    ransac.seed = HashCombine(options_.seed, current * 1000003ULL + candidate);
    const std::optional<Sim3Result> estimate =
        EstimateSim3Ransac(ransac, camera_, matches);
    if (!estimate) continue;
    Sim3d current_from_loop = estimate->cam1_from_cam2;
    std::vector<Sim3Match> inliers;
    for (size_t k = 0; k < matches.size(); ++k) {
      if (estimate->inlier[k]) inliers.push_back(matches[k]);
    }
    const Sim3OptimizerSummary refined =
        OptimizeSim3(Sim3OptimizerOptions{}, camera_, inliers, &current_from_loop);
    if (!refined.success || refined.num_inliers < options_.min_sim3_inliers) continue;

    // Project the loop keyframe's neighbourhood into the current keyframe
    // through the loop similarity to gather more matches.
    loop_matches_.assign(kf->points.size(), kNoId);
    for (size_t k = 0, n = 0; k < matches.size(); ++k) {
      if (!estimate->inlier[k]) continue;
      if (refined.inlier[n++]) {
        loop_matches_[static_cast<size_t>(keypoint_of[k])] =
            matched[static_cast<size_t>(keypoint_of[k])];
      }
    }
    loop_points_.clear();
    std::set<PointId> seen;
    std::vector<KeyframeId> group = loop->BestCovisible(-1);
    group.push_back(candidate);
    for (KeyframeId g : group) {
      const Keyframe* gk = loop_map.keyframe(g);
      if (gk == nullptr) continue;
      for (PointId p : gk->points) {
        if (p != kNoId && loop_map.point(p) != nullptr && seen.insert(p).second)
          loop_points_.push_back(p);
      }
    }
    current_from_world_ = current_from_loop * ToSim3(loop->cam_from_world);
    matcher_.SearchBySim3Projection(loop_map, kf->features, current_from_world_,
                                    loop_points_, &loop_matches_, 10.0);
    int total = 0;
    for (PointId p : loop_matches_) total += p != kNoId;
    result->loop_matches = total;
    if (total >= options_.min_loop_matches) {
      loop_keyframe_ = candidate;
      result->loop_keyframe = candidate;
      result->scale = current_from_loop.scale;
      result->scale_held = refined.scale_held;
      return true;
    }
  }
  return false;
}

LoopCloser::LoopCorrection LoopCloser::CorrectNeighbourhood(KeyframeId current) {
  map_->UpdateConnections(current);
  Keyframe* kf = map_->keyframe(current);
  // Connected keyframes get the correction of the current one, carried by
  // their relative pose (ORB-SLAM's CorrectLoop).
  std::vector<KeyframeId> connected = kf->BestCovisible(-1);
  connected.push_back(current);
  LoopCorrection c;
  const Rigid3d world_from_current = kf->cam_from_world.Inverse();
  for (KeyframeId id : connected) {
    const Keyframe* k = map_->keyframe(id);
    c.uncorrected[id] = ToSim3(k->cam_from_world);
    c.corrected[id] = id == current ? current_from_world_
                                    : ToSim3(k->cam_from_world * world_from_current) *
                                          current_from_world_;
  }
  for (const auto& [id, s_corrected] : c.corrected) {
    const Sim3d world_from_corrected = s_corrected.Inverse();
    for (PointId pid : map_->keyframe(id)->points) {
      MapPoint* p = pid == kNoId ? nullptr : map_->point(pid);
      if (p == nullptr || c.corrected_by.count(pid) != 0) continue;
      p->position = world_from_corrected * (c.uncorrected[id] * p->position);
      c.corrected_by[pid] = id;
    }
  }
  for (const auto& [id, s_corrected] : c.corrected)
    map_->keyframe(id)->cam_from_world = ToRigid(s_corrected);
  for (const auto& [pid, id] : c.corrected_by) map_->UpdatePointStatistics(pid);
  return c;
}

std::map<KeyframeId, std::set<KeyframeId>> LoopCloser::FuseLoopPoints(
    KeyframeId current, const LoopCorrection& c) {
  Keyframe* kf = map_->keyframe(current);
  for (size_t i = 0; i < loop_matches_.size(); ++i) {
    const PointId loop_point = loop_matches_[i];
    if (loop_point == kNoId || map_->point(loop_point) == nullptr) continue;
    const PointId existing = kf->points[i];
    if (existing != kNoId && map_->point(existing) != nullptr) {
      map_->ReplacePoint(existing, loop_point);
    } else if (map_->point(loop_point)->observations.count(current) == 0) {
      map_->AddObservation(loop_point, current, static_cast<int>(i));
      map_->UpdatePointStatistics(loop_point);
    }
  }
  std::map<KeyframeId, std::set<KeyframeId>> previous_neighbours;
  for (const auto& [id, s] : c.corrected) {
    const std::vector<KeyframeId> before = map_->keyframe(id)->BestCovisible(-1);
    previous_neighbours[id] = std::set<KeyframeId>(before.begin(), before.end());
  }
  for (const auto& [id, s] : c.corrected) {
    matcher_.Fuse(map_, id, loop_points_, 4.0, &s, /*prefer_incoming=*/true);
  }
  // New links created by the fusion: the loop connections.
  std::map<KeyframeId, std::set<KeyframeId>> loop_connections;
  for (const auto& [id, s] : c.corrected) {
    map_->UpdateConnections(id);
    for (KeyframeId n : map_->keyframe(id)->BestCovisible(-1)) {
      if (previous_neighbours[id].count(n) == 0 && c.corrected.count(n) == 0)
        loop_connections[id].insert(n);
    }
  }
  return loop_connections;
}

void LoopCloser::OptimizeEssentialGraph(
    const LoopCorrection& c,
    const std::map<KeyframeId, std::set<KeyframeId>>& loop_connections) {
  // Spanning tree, loop edges, strong covisibility, and the new loop
  // connections; the loop keyframe (and the first) held fixed.
  PoseGraph graph;
  std::map<KeyframeId, int> node;
  std::vector<KeyframeId> ids;
  std::vector<Sim3d> before;  // measurement poses (uncorrected where known)
  for (const auto& [id, k] : map_->keyframes()) {
    node[id] = static_cast<int>(ids.size());
    ids.push_back(id);
    auto corrected = c.corrected.find(id);
    graph.cam_from_world.push_back(
        corrected != c.corrected.end() ? corrected->second : ToSim3(k.cam_from_world));
    graph.fixed.push_back(id == loop_keyframe_ || k.fixed);
    auto u = c.uncorrected.find(id);
    before.push_back(u != c.uncorrected.end() ? u->second : ToSim3(k.cam_from_world));
  }
  auto add_edge = [&](KeyframeId a, KeyframeId b, bool use_corrected) {
    if (node.count(a) == 0 || node.count(b) == 0 || a == b) return;
    const int i = node[a], j = node[b];
    const Sim3d& si = use_corrected ? graph.cam_from_world[i] : before[i];
    const Sim3d& sj = use_corrected ? graph.cam_from_world[j] : before[j];
    graph.edges.push_back({i, j, sj * si.Inverse(), 1.0});
  };
  std::set<std::pair<KeyframeId, KeyframeId>> added;
  auto add_once = [&](KeyframeId a, KeyframeId b, bool use_corrected) {
    const auto key = std::minmax(a, b);
    if (added.insert(key).second) add_edge(a, b, use_corrected);
  };
  for (const auto& [id, links] : loop_connections) {
    for (KeyframeId n : links) add_once(id, n, true);
  }
  for (const auto& [id, k] : map_->keyframes()) {
    if (k.parent != kNoId) add_once(id, k.parent, false);
    for (KeyframeId l : k.loop_edges) add_once(id, l, false);
    for (KeyframeId n : k.CovisibleWithWeight(options_.essential_min_weight))
      add_once(id, n, false);
  }
  bool any_fixed = false;
  for (bool f : graph.fixed) any_fixed = any_fixed || f;
  if (!any_fixed) graph.fixed[0] = true;
  const std::vector<Sim3d> initial = graph.cam_from_world;
  OptimizePoseGraph(options_.pose_graph, &graph);

  // Poses from the optimised similarities; points follow the keyframe that
  // corrected them (or their reference keyframe).
  std::map<KeyframeId, std::pair<Sim3d, Sim3d>> change;  // before, after
  for (size_t n = 0; n < ids.size(); ++n)
    change[ids[n]] = {initial[n], graph.cam_from_world[n]};
  for (const auto& [pid, p] : map_->points()) {
    auto by = c.corrected_by.find(pid);
    const KeyframeId ref = by != c.corrected_by.end() ? by->second : p.reference_keyframe;
    auto it = change.find(ref);
    if (it == change.end()) continue;
    map_->point(pid)->position =
        it->second.second.Inverse() * (it->second.first * p.position);
  }
  for (size_t n = 0; n < ids.size(); ++n) {
    map_->keyframe(ids[n])->cam_from_world = ToRigid(graph.cam_from_world[n]);
  }
  for (const auto& [pid, p] : map_->points()) map_->UpdatePointStatistics(pid);
}

void LoopCloser::CorrectLoop(KeyframeId current) {
  const LoopCorrection correction = CorrectNeighbourhood(current);
  // Fuse the loop's points into the current keyframe and its neighbours.
  const std::map<KeyframeId, std::set<KeyframeId>> loop_connections =
      FuseLoopPoints(current, correction);
  OptimizeEssentialGraph(correction, loop_connections);
  map_->keyframe(current)->loop_edges.insert(loop_keyframe_);
  map_->keyframe(loop_keyframe_)->loop_edges.insert(current);
  map_->BumpGeneration();
}

void LoopCloser::GlobalBundleAdjustment() {
  BaProblem problem;
  std::vector<KeyframeId> camera_ids;
  std::vector<PointId> point_ids;
  uint64_t generation = 0;
  size_t keyframe_count = 0;
  {
    auto lock = map_->Lock();
    generation = map_->generation();
    keyframe_count = map_->KeyframeCount();
    std::map<KeyframeId, int> index;
    for (const auto& [id, k] : map_->keyframes()) {
      index[id] = static_cast<int>(camera_ids.size());
      camera_ids.push_back(id);
      problem.cam_from_world.push_back(k.cam_from_world);
      problem.camera_fixed.push_back(k.fixed);
    }
    if (std::none_of(problem.camera_fixed.begin(), problem.camera_fixed.end(),
                     [](bool f) { return f; })) {
      problem.camera_fixed[0] = true;
    }
    for (const auto& [pid, p] : map_->points()) {
      const int pi = static_cast<int>(point_ids.size());
      point_ids.push_back(pid);
      problem.points_world.push_back(p.position);
      for (const auto& [kf_id, kp] : p.observations) {
        const Keyframe* k = map_->keyframe(kf_id);
        problem.observations.push_back(
            {index.at(kf_id), pi, k->features.pixels[static_cast<size_t>(kp)],
             map_->pyramid().inv_sigma2[k->features.level(kp)]});
      }
    }
  }
  BundleAdjustmentOptions ba;
  ba.max_iterations = options_.global_ba_iterations;
  ba.remove_outliers_and_refine = false;
  BundleAdjust(ba, camera_, &problem);
  auto lock = map_->Lock();
  // Work on a map that changed meanwhile (realtime mode) is dropped.
  if (map_->generation() != generation || map_->KeyframeCount() != keyframe_count) return;
  for (size_t c = 0; c < camera_ids.size(); ++c) {
    if (Keyframe* k = map_->keyframe(camera_ids[c]))
      k->cam_from_world = problem.cam_from_world[c];
  }
  for (size_t n = 0; n < point_ids.size(); ++n) {
    if (MapPoint* p = map_->point(point_ids[n])) p->position = problem.points_world[n];
  }
  map_->BumpGeneration();
}

}  // namespace ptisim::slam
