#include "slam/frontend/orb_matcher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "slam/core/check.h"

namespace ptisim::slam {
namespace {

constexpr int kHistogramBins = 30;

// Best and second-best candidate of one search.
struct Best {
  int distance = std::numeric_limits<int>::max();
  int second = std::numeric_limits<int>::max();
  int index = -1;
  int level = -1, second_level = -1;
  void Offer(int d, int i, int lvl = -1) {
    if (d < distance) {
      second = distance;
      second_level = level;
      distance = d;
      index = i;
      level = lvl;
    } else if (d < second) {
      second = d;
      second_level = lvl;
    }
  }
};

float AngleChange(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  float d = a.angle - b.angle;
  if (d < 0.0f) d += 360.0f;
  return d;
}

// Fundamental matrix F21 of two posed views: x2^T F21 x1 = 0, so F21 x1 is
// the epipolar line of x1 in image 2.
Eigen::Matrix3d FundamentalFromPoses(const Camera& camera, const Rigid3d& cam1_from_world,
                                     const Rigid3d& cam2_from_world) {
  const Rigid3d cam2_from_cam1 = cam2_from_world * cam1_from_world.Inverse();
  const Eigen::Vector3d& t = cam2_from_cam1.translation;
  Eigen::Matrix3d t_cross;
  t_cross << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d essential = t_cross * cam2_from_cam1.RotationMatrix();
  const Eigen::Matrix3d k_inv = camera.K().inverse();
  return k_inv.transpose() * essential * k_inv;
}

// Calls visit(indices1, indices2) for every vocabulary node both feature
// vectors contain (both are sorted by node: a merge walk).
template <typename Visit>
void ForEachSharedNode(const FeatureVector& a, const FeatureVector& b, Visit visit) {
  auto it1 = a.begin();
  auto it2 = b.begin();
  while (it1 != a.end() && it2 != b.end()) {
    if (it1->node < it2->node) {
      ++it1;
    } else if (it2->node < it1->node) {
      ++it2;
    } else {
      visit(it1->feature_indices, it2->feature_indices);
      ++it1;
      ++it2;
    }
  }
}

// The rotation-consistency check applied to a search's matches: entry
// which[k] of `matches`, whose keypoint orientation changed by changes[k],
// is reset to `none` unless the change falls in a dominant bin. Returns how
// many matches remain.
template <typename T>
int DropRotationOutliers(const std::vector<float>& changes, const std::vector<int>& which,
                         T none, std::vector<T>* matches) {
  const std::vector<bool> keep = OrbMatcher::RotationConsistent(changes);
  int kept = 0;
  for (size_t k = 0; k < which.size(); ++k) {
    if (keep[k]) {
      ++kept;
    } else {
      (*matches)[static_cast<size_t>(which[k])] = none;
    }
  }
  return kept;
}

// The keypoint of `features` nearest in descriptor to `descriptor` among
// those within `radius_px` of `pixel`, at `level` or the one below, that
// `accept` takes.
template <typename Accept>
Best BestAtLevel(const Features& features, const Eigen::Vector2d& pixel, double radius_px,
                 int level, const cv::Mat& descriptor, Accept accept) {
  Best best;
  for (int j : features.grid.InRadius(pixel, radius_px)) {
    const int kp_level = features.level(j);
    if (kp_level < level - 1 || kp_level > level || !accept(j)) continue;
    best.Offer(DescriptorDistance(descriptor, features.descriptors.row(j)), j);
  }
  return best;
}

}  // namespace

std::vector<bool> OrbMatcher::RotationConsistent(
    const std::vector<float>& angle_changes_deg) {
  std::array<std::vector<int>, kHistogramBins> bins;
  for (size_t i = 0; i < angle_changes_deg.size(); ++i) {
    int bin =
        static_cast<int>(std::lround(angle_changes_deg[i] * kHistogramBins / 360.0f));
    if (bin == kHistogramBins) bin = 0;
    bins[static_cast<size_t>(bin)].push_back(static_cast<int>(i));
  }
  std::array<int, kHistogramBins> order;
  for (int i = 0; i < kHistogramBins; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return bins[a].size() > bins[b].size(); });
  std::vector<bool> keep(angle_changes_deg.size(), false);
  const size_t top = bins[order[0]].size();
  for (int k = 0; k < 3; ++k) {
    const auto& bin = bins[order[k]];
    // A bin much smaller than the dominant one is noise, as in ORB-SLAM.
    if (k > 0 && bin.size() < 0.1 * top) break;
    for (int i : bin) keep[static_cast<size_t>(i)] = true;
  }
  return keep;
}

std::vector<int> OrbMatcher::SearchForInitialization(
    const Features& f1, const Features& f2, std::vector<Eigen::Vector2d>* predicted,
    double window_px) const {
  std::vector<int> matches12(f1.keypoints.size(), -1);
  std::vector<int> matches21(f2.keypoints.size(), -1);
  std::vector<int> distance21(f2.keypoints.size(), std::numeric_limits<int>::max());
  for (int i1 = 0; i1 < f1.size(); ++i1) {
    // ORB-SLAM uses level 0 only; with features spread over cells a corner
    // is not always re-detected at level 0, so every level is searched at
    // its own level, which keeps enough matches while parallax builds up.
    const int level = f1.level(i1);
    Best best;
    for (int i2 : f2.grid.InRadius((*predicted)[static_cast<size_t>(i1)],
                                   radius_scale_ * window_px, level, level)) {
      const int d = DescriptorDistance(f1.descriptors, i1, f2.descriptors, i2);
      if (d > distance21[static_cast<size_t>(i2)]) continue;
      best.Offer(d, i2);
    }
    if (best.index < 0 || best.distance > kMatchThresholdLow) continue;
    if (best.distance >= 0.9 * best.second) continue;
    const size_t i2 = static_cast<size_t>(best.index);
    if (matches21[i2] >= 0) matches12[static_cast<size_t>(matches21[i2])] = -1;
    matches12[static_cast<size_t>(i1)] = best.index;
    matches21[i2] = i1;
    distance21[i2] = best.distance;
  }
  if (options_.check_orientation) {
    std::vector<float> changes;
    std::vector<int> which;
    for (int i1 = 0; i1 < f1.size(); ++i1) {
      if (matches12[static_cast<size_t>(i1)] < 0) continue;
      changes.push_back(AngleChange(f1.keypoints[static_cast<size_t>(i1)],
                                    f2.keypoints[static_cast<size_t>(matches12[i1])]));
      which.push_back(i1);
    }
    DropRotationOutliers(changes, which, -1, &matches12);
  }
  for (int i1 = 0; i1 < f1.size(); ++i1) {
    if (matches12[static_cast<size_t>(i1)] >= 0) {
      (*predicted)[static_cast<size_t>(i1)] =
          f2.pixels[static_cast<size_t>(matches12[i1])];
    }
  }
  return matches12;
}

int OrbMatcher::SearchByProjection(const Map& map, const MatchImage& current,
                                   const Features& last_features,
                                   const std::vector<PointId>& last_points,
                                   const std::vector<bool>& last_outlier,
                                   double radius_px) const {
  const Features& f = *current.features;
  std::vector<PointId>& matches = *current.points;
  std::vector<float> changes;
  std::vector<int> which;
  for (size_t i = 0; i < last_points.size(); ++i) {
    if (last_points[i] == kNoId || last_outlier[i]) continue;
    const MapPoint* p = map.point(last_points[i]);
    if (p == nullptr) continue;
    const auto pixel = ProjectUndistorted(camera_, current.cam_from_world * p->position);
    if (!pixel || !bounds_.Contains(*pixel)) continue;
    const int level = last_features.level(static_cast<int>(i));
    const double radius = SearchRadius(radius_px, level);
    Best best;
    for (int j : f.grid.InRadius(*pixel, radius, std::max(0, level - 1), level + 1)) {
      if (matches[static_cast<size_t>(j)] != kNoId) continue;
      best.Offer(DescriptorDistance(p->descriptor, f.descriptors.row(j)), j);
    }
    if (best.index < 0 || best.distance > kMatchThresholdHigh) continue;
    matches[static_cast<size_t>(best.index)] = p->id;
    changes.push_back(AngleChange(last_features.keypoints[i],
                                  f.keypoints[static_cast<size_t>(best.index)]));
    which.push_back(best.index);
  }
  if (!options_.check_orientation) return static_cast<int>(which.size());
  return DropRotationOutliers(changes, which, kNoId, &matches);
}

int OrbMatcher::SearchLocalPoints(Map* map, const MatchImage& current,
                                  const std::vector<PointId>& candidates,
                                  double radius_factor) const {
  const Features& f = *current.features;
  std::vector<PointId>& matches = *current.points;
  const Eigen::Vector3d center = current.cam_from_world.Inverse().translation;
  int count = 0;
  for (PointId id : candidates) {
    MapPoint* p = map->point(id);
    if (p == nullptr) continue;
    // Frustum test (ORB-SLAM's isInFrustum): in the image, within the point's
    // scale-invariance range, seen from less than 60 degrees off its normal.
    const auto pixel = ProjectUndistorted(camera_, current.cam_from_world * p->position);
    if (!pixel || !bounds_.Contains(*pixel)) continue;
    const Eigen::Vector3d ray = p->position - center;
    const double distance = ray.norm();
    if (distance < 0.8 * p->min_distance || distance > 1.2 * p->max_distance) continue;
    const double view_cos = ray.dot(p->normal) / distance;
    if (view_cos < 0.5) continue;
    ++p->visible;
    const int level = p->PredictLevel(distance, pyramid_);
    const double radius =
        SearchRadius(radius_factor * (view_cos > 0.998 ? 2.5 : 4.0), level);
    Best best;
    for (int j : f.grid.InRadius(*pixel, radius, std::max(0, level - 1), level)) {
      if (matches[static_cast<size_t>(j)] != kNoId) continue;
      best.Offer(DescriptorDistance(p->descriptor, f.descriptors.row(j)), j, f.level(j));
    }
    if (best.index < 0 || best.distance > kMatchThresholdHigh) continue;
    // Ratio test only between candidates of the same level (ORB-SLAM).
    if (best.level == best.second_level && best.distance > 0.8 * best.second) continue;
    matches[static_cast<size_t>(best.index)] = id;
    ++count;
  }
  return count;
}

int OrbMatcher::SearchByBow(const Map& map, const Keyframe& keyframe,
                            const MatchImage& image) const {
  const Features& kf = keyframe.features;
  const Features& f = *image.features;
  std::vector<PointId>& matches = *image.points;
  std::vector<float> changes;
  std::vector<int> which;
  ForEachSharedNode(
      kf.feature_vector, f.feature_vector,
      [&](const std::vector<int>& indices1, const std::vector<int>& indices2) {
        for (int i1 : indices1) {
          const PointId pid = keyframe.points[static_cast<size_t>(i1)];
          if (pid == kNoId || map.point(pid) == nullptr) continue;
          Best best;
          for (int i2 : indices2) {
            if (matches[static_cast<size_t>(i2)] != kNoId) continue;
            best.Offer(DescriptorDistance(kf.descriptors, i1, f.descriptors, i2), i2);
          }
          if (best.index < 0 || best.distance > kMatchThresholdLow) continue;
          if (best.distance >= options_.nn_ratio * best.second) continue;
          matches[static_cast<size_t>(best.index)] = pid;
          changes.push_back(AngleChange(kf.keypoints[static_cast<size_t>(i1)],
                                        f.keypoints[static_cast<size_t>(best.index)]));
          which.push_back(best.index);
        }
      });
  if (!options_.check_orientation) return static_cast<int>(which.size());
  return DropRotationOutliers(changes, which, kNoId, &matches);
}

std::vector<PointId> OrbMatcher::SearchByBow(const Map& map, const Keyframe& kf1,
                                             const Keyframe& kf2) const {
  std::vector<PointId> matches(kf1.points.size(), kNoId);
  std::vector<bool> taken2(kf2.points.size(), false);
  std::vector<float> changes;
  std::vector<int> which;
  ForEachSharedNode(
      kf1.features.feature_vector, kf2.features.feature_vector,
      [&](const std::vector<int>& indices1, const std::vector<int>& indices2) {
        for (int i1 : indices1) {
          if (kf1.points[static_cast<size_t>(i1)] == kNoId) continue;
          Best best;
          for (int i2 : indices2) {
            const PointId p2 = kf2.points[static_cast<size_t>(i2)];
            if (p2 == kNoId || taken2[static_cast<size_t>(i2)] ||
                map.point(p2) == nullptr)
              continue;
            best.Offer(DescriptorDistance(kf1.features.descriptors, i1,
                                          kf2.features.descriptors, i2),
                       i2);
          }
          if (best.index < 0 || best.distance > kMatchThresholdLow) continue;
          if (best.distance >= options_.nn_ratio * best.second) continue;
          matches[static_cast<size_t>(i1)] = kf2.points[static_cast<size_t>(best.index)];
          taken2[static_cast<size_t>(best.index)] = true;
          changes.push_back(
              AngleChange(kf1.features.keypoints[static_cast<size_t>(i1)],
                          kf2.features.keypoints[static_cast<size_t>(best.index)]));
          which.push_back(i1);
        }
      });
  if (options_.check_orientation) DropRotationOutliers(changes, which, kNoId, &matches);
  return matches;
}

std::vector<std::pair<int, int>> OrbMatcher::SearchForTriangulation(
    const Keyframe& kf1, const Keyframe& kf2) const {
  const Eigen::Matrix3d f21 =
      FundamentalFromPoses(camera_, kf1.cam_from_world, kf2.cam_from_world);
  // Epipole of camera 1 in image 2: matches next to it are unreliable. Within
  // 10 px at the reference camera (an angle: scaled), squared, times the
  // keypoint's level scale.
  const auto epipole = ProjectUndistorted(camera_, kf2.cam_from_world * kf1.Center());
  const double epipole_exclusion_px2 = 100.0 * radius_scale_ * radius_scale_;
  std::vector<int> match12(kf1.points.size(), -1);
  std::vector<bool> taken2(kf2.points.size(), false);
  ForEachSharedNode(
      kf1.features.feature_vector, kf2.features.feature_vector,
      [&](const std::vector<int>& indices1, const std::vector<int>& indices2) {
        for (int i1 : indices1) {
          if (kf1.points[static_cast<size_t>(i1)] != kNoId) continue;
          const Eigen::Vector3d x1 =
              kf1.features.pixels[static_cast<size_t>(i1)].homogeneous();
          const Eigen::Vector3d line = f21 * x1;  // epipolar line in image 2
          const double line_norm2 = line.head<2>().squaredNorm();
          int best_distance = kMatchThresholdLow + 1, best = -1;
          for (int i2 : indices2) {
            if (kf2.points[static_cast<size_t>(i2)] != kNoId ||
                taken2[static_cast<size_t>(i2)])
              continue;
            const int d = DescriptorDistance(kf1.features.descriptors, i1,
                                             kf2.features.descriptors, i2);
            if (d >= best_distance) continue;
            const Eigen::Vector2d& x2 = kf2.features.pixels[static_cast<size_t>(i2)];
            const double level_scale =
                pyramid_.scale[static_cast<size_t>(kf2.features.level(i2))];
            if (epipole &&
                (x2 - *epipole).squaredNorm() < epipole_exclusion_px2 * level_scale)
              continue;
            const double e = line.dot(x2.homogeneous());
            const double distance2 = e * e / std::max(line_norm2, 1e-12);
            if (distance2 >=
                3.84 * pyramid_.sigma2[static_cast<size_t>(kf2.features.level(i2))])
              continue;
            best_distance = d;
            best = i2;
          }
          if (best >= 0) {
            match12[static_cast<size_t>(i1)] = best;
            taken2[static_cast<size_t>(best)] = true;
          }
        }
      });
  std::vector<float> changes;
  std::vector<std::pair<int, int>> pairs;
  for (size_t i1 = 0; i1 < match12.size(); ++i1) {
    if (match12[i1] < 0) continue;
    pairs.push_back({static_cast<int>(i1), match12[i1]});
    changes.push_back(
        AngleChange(kf1.features.keypoints[i1],
                    kf2.features.keypoints[static_cast<size_t>(match12[i1])]));
  }
  if (!options_.check_orientation) return pairs;
  const std::vector<bool> keep = RotationConsistent(changes);
  std::vector<std::pair<int, int>> kept;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (keep[k]) kept.push_back(pairs[k]);
  }
  return kept;
}

std::optional<OrbMatcher::Sighting> OrbMatcher::Sight(const MapPoint& point,
                                                      const Sim3d& cam_from_world,
                                                      const Eigen::Vector3d& center,
                                                      double radius_px) const {
  const auto pixel = ProjectUndistorted(camera_, cam_from_world * point.position);
  if (!pixel || !bounds_.Contains(*pixel)) return std::nullopt;
  const Eigen::Vector3d ray = point.position - center;
  const double distance = ray.norm();
  if (distance < 0.8 * point.min_distance || distance > 1.2 * point.max_distance)
    return std::nullopt;
  if (ray.dot(point.normal) < 0.5 * distance) return std::nullopt;
  Sighting seen;
  seen.pixel = *pixel;
  seen.level = point.PredictLevel(distance, pyramid_);
  seen.radius_px = SearchRadius(radius_px, seen.level);
  return seen;
}

int OrbMatcher::Fuse(Map* map, KeyframeId keyframe_id, const std::vector<PointId>& points,
                     double radius_px, const Sim3d* cam_from_world,
                     bool prefer_incoming) const {
  Keyframe* kf = map->keyframe(keyframe_id);
  PTISIM_CHECK(kf != nullptr);
  const Sim3d pose = cam_from_world != nullptr ? *cam_from_world
                                               : Sim3d(1.0, kf->cam_from_world.rotation,
                                                       kf->cam_from_world.translation);
  const Eigen::Vector3d center = pose.Inverse().translation;
  int fused = 0;
  for (PointId id : points) {
    MapPoint* p = map->point(id);
    if (p == nullptr || p->observations.count(keyframe_id) != 0) continue;
    const std::optional<Sighting> seen = Sight(*p, pose, center, radius_px);
    if (!seen) continue;
    const Best best = BestAtLevel(
        kf->features, seen->pixel, seen->radius_px, seen->level, p->descriptor,
        [&](int j) {
          // The keypoint must also lie within the 95 % reprojection gate.
          const double e2 =
              (kf->features.pixels[static_cast<size_t>(j)] - seen->pixel).squaredNorm();
          return e2 * pyramid_.inv_sigma2[static_cast<size_t>(kf->features.level(j))] <=
                 5.99;
        });
    if (best.index < 0 || best.distance > kMatchThresholdLow) continue;
    const PointId existing = kf->points[static_cast<size_t>(best.index)];
    if (existing != kNoId && map->point(existing) != nullptr) {
      const MapPoint* e = map->point(existing);
      const bool keep_incoming =
          prefer_incoming || p->observations.size() > e->observations.size();
      if (keep_incoming) {
        map->ReplacePoint(existing, id);
      } else {
        map->ReplacePoint(id, existing);
      }
    } else {
      map->AddObservation(id, keyframe_id, best.index);
      map->UpdatePointStatistics(id);
    }
    ++fused;
  }
  return fused;
}

int OrbMatcher::SearchBySim3Projection(const Map& map, const Features& features,
                                       const Sim3d& cam_from_world,
                                       const std::vector<PointId>& points,
                                       std::vector<PointId>* matches,
                                       double radius_px) const {
  const Eigen::Vector3d center = cam_from_world.Inverse().translation;
  int count = 0;
  for (PointId id : points) {
    const MapPoint* p = map.point(id);
    if (p == nullptr) continue;
    if (std::find(matches->begin(), matches->end(), id) != matches->end()) continue;
    const std::optional<Sighting> seen = Sight(*p, cam_from_world, center, radius_px);
    if (!seen) continue;
    const Best best = BestAtLevel(features, seen->pixel, seen->radius_px, seen->level,
                                  p->descriptor, [&](int j) {
                                    return (*matches)[static_cast<size_t>(j)] ==
                                           kNoId;  // fills unmatched ones only
                                  });
    if (best.index < 0 || best.distance > kMatchThresholdLow) continue;
    (*matches)[static_cast<size_t>(best.index)] = id;
    ++count;
  }
  return count;
}

}  // namespace ptisim::slam
