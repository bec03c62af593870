#include "slam/map/map.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "slam/core/check.h"
#include "slam/core/hamming.h"

namespace ptisim::slam {
namespace {

constexpr int kCovisibilityMinWeight = 15;  // ORB-SLAM's edge threshold

}  // namespace

ScalePyramid ScalePyramid::Make(int levels, double factor) {
  ScalePyramid p;
  p.levels = levels;
  p.factor = factor;
  for (int level = 0; level < levels; ++level) {
    const double s = std::pow(factor, level);
    p.scale.push_back(s);
    p.sigma2.push_back(s * s);
    p.inv_sigma2.push_back(1.0 / (s * s));
  }
  return p;
}

std::vector<KeyframeId> Keyframe::BestCovisible(int n) const {
  std::vector<KeyframeId> ids;
  for (const auto& [weight, id] : ordered_covisible) {
    if (n >= 0 && static_cast<int>(ids.size()) >= n) break;
    ids.push_back(id);
  }
  return ids;
}

std::vector<KeyframeId> Keyframe::CovisibleWithWeight(int min_weight) const {
  std::vector<KeyframeId> ids;
  for (const auto& [weight, id] : ordered_covisible) {
    if (weight < min_weight) break;
    ids.push_back(id);
  }
  return ids;
}

int Keyframe::TrackedPoints(const Map& map, int min_observations) const {
  int count = 0;
  for (PointId id : points) {
    const MapPoint* p = id == kNoId ? nullptr : map.point(id);
    if (p != nullptr && static_cast<int>(p->observations.size()) >= min_observations)
      ++count;
  }
  return count;
}

double Keyframe::MedianDepth(const Map& map) const {
  std::vector<double> depths;
  for (PointId id : points) {
    const MapPoint* p = id == kNoId ? nullptr : map.point(id);
    if (p != nullptr) depths.push_back((cam_from_world * p->position).z());
  }
  if (depths.empty()) return -1.0;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return depths[depths.size() / 2];
}

int MapPoint::PredictLevel(double distance, const ScalePyramid& pyramid) const {
  const double ratio = max_distance / std::max(distance, 1e-12);
  int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(pyramid.factor)));
  return std::clamp(level, 0, pyramid.levels - 1);
}

Keyframe& Map::AddKeyframe(Keyframe keyframe) {
  keyframe.id = next_keyframe_id_++;
  // Point entries the caller filled are kept; local mapping adds the views.
  keyframe.points.resize(keyframe.features.keypoints.size(), kNoId);
  const KeyframeId id = keyframe.id;
  return keyframes_.emplace(id, std::move(keyframe)).first->second;
}

MapPoint& Map::AddPoint(const Eigen::Vector3d& position, KeyframeId reference) {
  MapPoint p;
  p.id = next_point_id_++;
  p.position = position;
  p.reference_keyframe = reference;
  p.first_keyframe = reference;
  const PointId id = p.id;
  return points_.emplace(id, std::move(p)).first->second;
}

Keyframe* Map::keyframe(KeyframeId id) {
  auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : &it->second;
}
const Keyframe* Map::keyframe(KeyframeId id) const {
  auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : &it->second;
}
MapPoint* Map::point(PointId id) {
  auto it = points_.find(id);
  return it == points_.end() ? nullptr : &it->second;
}
const MapPoint* Map::point(PointId id) const {
  auto it = points_.find(id);
  return it == points_.end() ? nullptr : &it->second;
}

void Map::AddObservation(PointId point_id, KeyframeId keyframe_id, int index) {
  MapPoint* p = point(point_id);
  Keyframe* kf = keyframe(keyframe_id);
  PTISIM_CHECK(p != nullptr && kf != nullptr);
  PTISIM_CHECK(index >= 0 && index < static_cast<int>(kf->points.size()));
  if (p->observations.count(keyframe_id) != 0) return;
  p->observations[keyframe_id] = index;
  kf->points[static_cast<size_t>(index)] = point_id;
}

void Map::EraseObservation(PointId point_id, KeyframeId keyframe_id) {
  MapPoint* p = point(point_id);
  if (p == nullptr) return;
  auto it = p->observations.find(keyframe_id);
  if (it == p->observations.end()) return;
  if (Keyframe* kf = keyframe(keyframe_id))
    kf->points[static_cast<size_t>(it->second)] = kNoId;
  p->observations.erase(it);
  if (p->observations.size() <= 1) {
    ErasePoint(point_id);
    return;
  }
  if (p->reference_keyframe == keyframe_id)
    p->reference_keyframe = p->observations.begin()->first;
}

void Map::ErasePoint(PointId point_id) {
  MapPoint* p = point(point_id);
  if (p == nullptr) return;
  for (const auto& [kf_id, index] : p->observations) {
    if (Keyframe* kf = keyframe(kf_id)) {
      if (kf->points[static_cast<size_t>(index)] == point_id) {
        kf->points[static_cast<size_t>(index)] = kNoId;
      }
    }
  }
  points_.erase(point_id);
}

void Map::ReplacePoint(PointId old_id, PointId keep_id) {
  if (old_id == keep_id) return;
  MapPoint* old_point = point(old_id);
  MapPoint* keep = point(keep_id);
  if (old_point == nullptr || keep == nullptr) return;
  for (const auto& [kf_id, index] : old_point->observations) {
    Keyframe* kf = keyframe(kf_id);
    if (kf == nullptr) continue;
    if (keep->observations.count(kf_id) == 0) {
      keep->observations[kf_id] = index;
      kf->points[static_cast<size_t>(index)] = keep_id;
    } else {
      kf->points[static_cast<size_t>(index)] = kNoId;
    }
  }
  keep->visible += old_point->visible;
  keep->found += old_point->found;
  old_point->observations.clear();
  points_.erase(old_id);
  UpdatePointStatistics(keep_id);
}

void Map::UpdateConnections(KeyframeId keyframe_id) {
  Keyframe* kf = keyframe(keyframe_id);
  PTISIM_CHECK(kf != nullptr);
  std::map<KeyframeId, int> counts;
  for (PointId pid : kf->points) {
    const MapPoint* p = pid == kNoId ? nullptr : point(pid);
    if (p == nullptr) continue;
    for (const auto& [other, index] : p->observations) {
      if (other != keyframe_id) ++counts[other];
    }
  }
  // Drop the old reciprocal edges, then add the new ones.
  for (const auto& [other, weight] : kf->covisibility) {
    if (Keyframe* o = keyframe(other)) o->covisibility.erase(keyframe_id);
  }
  kf->covisibility.clear();
  KeyframeId best = kNoId;
  int best_weight = 0;
  for (const auto& [other, weight] : counts) {
    if (weight > best_weight) {
      best_weight = weight;
      best = other;
    }
    if (weight >= kCovisibilityMinWeight) kf->covisibility[other] = weight;
  }
  if (kf->covisibility.empty() && best != kNoId) kf->covisibility[best] = best_weight;
  auto reorder = [](Keyframe* k) {
    k->ordered_covisible.clear();
    for (const auto& [other, weight] : k->covisibility)
      k->ordered_covisible.push_back({weight, other});
    std::sort(k->ordered_covisible.begin(), k->ordered_covisible.end(),
              [](const auto& a, const auto& b) {
                return a.first != b.first ? a.first > b.first : a.second < b.second;
              });
  };
  for (const auto& [other, weight] : kf->covisibility) {
    if (Keyframe* o = keyframe(other)) {
      o->covisibility[keyframe_id] = weight;
      reorder(o);
    }
  }
  reorder(kf);
  // The spanning tree links each keyframe to its most covisible elder.
  if (kf->parent == kNoId && !kf->ordered_covisible.empty() &&
      keyframe_id != keyframes_.begin()->first) {
    for (const auto& [weight, other] : kf->ordered_covisible) {
      if (other < keyframe_id) {
        kf->parent = other;
        keyframe(other)->children.insert(keyframe_id);
        break;
      }
    }
  }
}

void Map::UpdatePointStatistics(PointId point_id) {
  MapPoint* p = point(point_id);
  if (p == nullptr || p->observations.empty()) return;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  // Each view's descriptor matrix and row, read in place: a cv::Mat row header
  // per view takes an atomic reference count, and this runs for every local
  // point after each BA.
  std::vector<std::pair<const cv::Mat*, int>> descriptors;
  descriptors.reserve(p->observations.size());
  for (const auto& [kf_id, index] : p->observations) {
    const Keyframe* kf = keyframe(kf_id);
    if (kf == nullptr) continue;
    normal += (p->position - kf->Center()).normalized();
    descriptors.emplace_back(&kf->features.descriptors, index);
  }
  if (descriptors.empty()) return;
  const auto bytes = [&](int i) {
    const auto& [matrix, row] = descriptors[static_cast<size_t>(i)];
    return matrix->ptr<uint8_t>(row);
  };
  p->normal = normal.normalized();
  const Keyframe* ref = keyframe(p->reference_keyframe);
  if (ref == nullptr) ref = keyframe(p->observations.begin()->first);
  const double distance = (p->position - ref->Center()).norm();
  const int level = ref->features.level(p->observations.at(ref->id));
  p->max_distance = distance * pyramid_.scale[static_cast<size_t>(level)];
  p->min_distance = p->max_distance / pyramid_.scale.back();
  // The representative descriptor has the least median distance to the others
  // (the distance matrix is symmetric: each pair is measured once).
  const int n = static_cast<int>(descriptors.size());
  std::vector<int> distances(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      distances[static_cast<size_t>(i) * n + j] =
          distances[static_cast<size_t>(j) * n + i] =
              HammingDistance256(bytes(i), bytes(j));
    }
  }
  int best = 0, best_median = 1 << 30;
  std::vector<int> d;
  for (int i = 0; n > 1 && i < n; ++i) {  // one view: it is the representative
    d.clear();
    for (int j = 0; j < n; ++j) {
      if (i != j) d.push_back(distances[static_cast<size_t>(i) * n + j]);
    }
    std::nth_element(d.begin(), d.begin() + (d.size() - 1) / 2, d.end());
    const int median = d[(d.size() - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  const auto& [best_matrix, best_row] = descriptors[static_cast<size_t>(best)];
  p->descriptor = best_matrix->row(best_row).clone();
}

void Map::EraseKeyframe(KeyframeId keyframe_id) {
  Keyframe* kf = keyframe(keyframe_id);
  if (kf == nullptr || kf->fixed) return;
  for (const auto& [other, weight] : kf->covisibility) {
    if (Keyframe* o = keyframe(other)) {
      o->covisibility.erase(keyframe_id);
      o->ordered_covisible.erase(
          std::remove_if(o->ordered_covisible.begin(), o->ordered_covisible.end(),
                         [&](const auto& e) { return e.second == keyframe_id; }),
          o->ordered_covisible.end());
    }
  }
  for (size_t i = 0; i < kf->points.size(); ++i) {
    if (kf->points[i] != kNoId) EraseObservation(kf->points[i], keyframe_id);
  }
  // Re-parent children: each picks its most covisible keyframe among those
  // already attached to the tree (the parent and its adopted siblings).
  std::set<KeyframeId> attached{kf->parent};
  std::set<KeyframeId> orphans = kf->children;
  while (!orphans.empty()) {
    KeyframeId best_child = kNoId, best_parent = kNoId;
    int best_weight = -1;
    for (KeyframeId child : orphans) {
      const Keyframe* c = keyframe(child);
      if (c == nullptr) continue;
      for (const auto& [weight, other] : c->ordered_covisible) {
        if (attached.count(other) != 0 && weight > best_weight) {
          best_weight = weight;
          best_child = child;
          best_parent = other;
        }
      }
    }
    if (best_child == kNoId) {
      // No covisible link to the tree: attach the rest to the old parent.
      for (KeyframeId child : orphans) {
        if (Keyframe* c = keyframe(child)) {
          c->parent = kf->parent;
          if (Keyframe* p = keyframe(kf->parent)) p->children.insert(child);
        }
      }
      break;
    }
    keyframe(best_child)->parent = best_parent;
    keyframe(best_parent)->children.insert(best_child);
    attached.insert(best_child);
    orphans.erase(best_child);
  }
  if (Keyframe* p = keyframe(kf->parent)) {
    p->children.erase(keyframe_id);
    erased_[keyframe_id] = {kf->parent, kf->cam_from_world * p->cam_from_world.Inverse()};
  }
  for (KeyframeId other : kf->loop_edges) {
    if (Keyframe* o = keyframe(other)) o->loop_edges.erase(keyframe_id);
  }
  keyframes_.erase(keyframe_id);
}

std::optional<Rigid3d> Map::KeyframePose(KeyframeId id) const {
  Rigid3d cam_from_ancestor;  // accumulated through removed keyframes
  for (int hops = 0; hops < 100000; ++hops) {
    if (const Keyframe* kf = keyframe(id)) return cam_from_ancestor * kf->cam_from_world;
    auto it = erased_.find(id);
    if (it == erased_.end()) return std::nullopt;
    cam_from_ancestor = cam_from_ancestor * it->second.second;
    id = it->second.first;
  }
  return std::nullopt;
}

std::vector<KeyframeId> GroupByCovisibility(const Map& map,
                                            const std::map<KeyframeId, double>& score,
                                            int neighbours, double ratio) {
  std::vector<std::pair<double, KeyframeId>> groups;
  double best_group = 0.0;
  for (const auto& [id, s] : score) {
    const Keyframe* kf = map.keyframe(id);
    if (kf == nullptr) continue;
    double accumulated = s, best_score = s;
    KeyframeId best = id;
    for (KeyframeId n : kf->BestCovisible(neighbours)) {
      auto it = score.find(n);
      if (it == score.end()) continue;
      accumulated += it->second;
      if (it->second > best_score) {
        best_score = it->second;
        best = n;
      }
    }
    groups.push_back({accumulated, best});
    best_group = std::max(best_group, accumulated);
  }
  std::set<KeyframeId> selected;
  for (const auto& [accumulated, id] : groups) {
    if (accumulated >= ratio * best_group) selected.insert(id);
  }
  return std::vector<KeyframeId>(selected.begin(), selected.end());
}

void Map::Clear() {
  keyframes_.clear();
  points_.clear();
  erased_.clear();
  ++generation_;
}

std::unique_ptr<Map> Map::Detach() {
  auto detached = std::make_unique<Map>(pyramid_);
  detached->keyframes_ = std::move(keyframes_);
  detached->points_ = std::move(points_);
  detached->erased_ = std::move(erased_);
  detached->generation_ = generation_;
  Clear();
  return detached;
}

void Map::Restore(Map&& other) {
  PTISIM_CHECK(keyframes_.empty());
  keyframes_ = std::move(other.keyframes_);
  points_ = std::move(other.points_);
  erased_ = std::move(other.erased_);
  other.Clear();
  ++generation_;
}

void Map::Absorb(Map&& other, const Sim3d& this_from_other) {
  const Sim3d other_from_this = this_from_other.Inverse();
  const double s = this_from_other.scale;
  for (auto& [id, kf] : other.keyframes_) {
    // The camera keeps its rotation relative to the scene, its distances scaled.
    const Sim3d cam_from_this =
        Sim3d(1.0, kf.cam_from_world.rotation, kf.cam_from_world.translation) *
        other_from_this;
    kf.cam_from_world =
        Rigid3d(cam_from_this.rotation, cam_from_this.translation / cam_from_this.scale);
    kf.fixed = false;
    PTISIM_CHECK(keyframes_.count(id) == 0);
    keyframes_.emplace(id, std::move(kf));
  }
  for (auto& [id, p] : other.points_) {
    p.position = this_from_other * p.position;
    p.normal = this_from_other.rotation * p.normal;
    p.min_distance *= s;
    p.max_distance *= s;
    PTISIM_CHECK(points_.count(id) == 0);
    points_.emplace(id, std::move(p));
  }
  for (auto& [id, parent_pose] : other.erased_) {
    parent_pose.second.translation *= s;
    erased_.emplace(id, parent_pose);
  }
  other.Clear();
  ++generation_;
}

}  // namespace ptisim::slam
