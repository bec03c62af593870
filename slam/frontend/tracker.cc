#include "slam/frontend/tracker.h"

#include <algorithm>
#include <iterator>
#include <map>
#include <set>

#include "slam/core/check.h"

namespace ptisim::slam {
const char* TrackingStateName(TrackingState state) {
  switch (state) {
    case TrackingState::kNotInitialized:
      return "not_initialized";
    case TrackingState::kOk:
      return "ok";
    case TrackingState::kLost:
      return "lost";
  }
  return "?";
}

bool Tracker::Options::Check() const {
  return orb.Check() && two_view.Check() && pose.Check() && min_init_matches >= 8 &&
         init_window_px > 0 && projection_radius_px > 0 && min_inliers > 0 &&
         min_inliers_after_reloc >= min_inliers && keyframe_max_frames > 0 &&
         keyframe_min_frames >= 0 && keyframe_ratio > 0 && keyframe_ratio <= 1 &&
         collapse_depth_ratio >= 0 && collapse_depth_ratio < 1 &&
         new_map_after_lost_s >= 0;
}

Tracker::Tracker(const Camera& camera, const Options& options,
                 const Vocabulary* vocabulary, KeyframeDatabase* database, Map* map)
    : camera_(camera),
      options_(options),
      extractor_(options.orb),
      matcher_(camera, map->pyramid(), OrbMatcher::Options{}),
      vocabulary_(vocabulary),
      database_(database),
      map_(map) {
  PTISIM_CHECK(options_.Check());
  PTISIM_CHECK(vocabulary_ != nullptr && database_ != nullptr && map_ != nullptr);
}

void Tracker::Reset() {
  state_ = TrackingState::kNotInitialized;
  init_frame_.reset();
  velocity_.reset();
  reference_keyframe_ = kNoId;
  local_keyframes_.clear();
  local_points_.clear();
}

void Tracker::ComputeBow(Features* features) const {
  if (!features->HasBow()) {
    vocabulary_->Transform(features->descriptors, &features->bow,
                           &features->feature_vector);
  }
}

TrackResult Tracker::Track(const cv::Mat& gray, TimestampNs t_ns, uint64_t frame_index,
                           bool mapper_idle) {
  const Stopwatch stopwatch;
  TrackResult result;
  result.frame_index = frame_index;
  result.t_ns = t_ns;
  OrbFeatures orb = extractor_.Extract(gray);
  result.extract_ms = stopwatch.ElapsedMs();

  current_ = Frame{};
  current_.index = frame_index;
  current_.t_ns = t_ns;
  current_.features = Features::From(std::move(orb.keypoints), std::move(orb.descriptors),
                                     camera_, ImageBounds::Of(camera_));
  current_.ResetMatches();

  auto lock = map_->Lock();
  if (state_ == TrackingState::kNotInitialized) {
    Initialize(&result);
    if (!result.initialised && RelocalizeInOtherMap(&result))
      state_ = TrackingState::kLost;
  }
  if (state_ != TrackingState::kNotInitialized && !result.initialised) {
    bool ok = false;
    // The last frame follows its reference keyframe if mapping moved it
    // (ORB-SLAM's UpdateLastFrame).
    if (const Keyframe* ref = map_->keyframe(last_reference_)) {
      last_.cam_from_world = last_from_reference_ * ref->cam_from_world;
    }
    if (state_ == TrackingState::kOk) {
      ok = velocity_ && TrackWithMotionModel();
      result.by_motion_model = ok;
      if (!ok) ok = TrackReferenceKeyframe();
    } else {
      ok = result.reactivated_map != 0 || Relocalize();
      result.relocalised = ok;
    }
    if (ok) ok = TrackLocalMap();
    const bool young =
        map_->KeyframeCount() <= static_cast<size_t>(options_.reset_below_keyframes);
    bool collapsed = false;
    if (ok && young && options_.collapse_depth_ratio > 0.0) {
      const double depth = MedianTrackedDepth();
      collapsed = depth > 0.0 && depth < options_.collapse_depth_ratio;
    }
    if (collapsed) {
      velocity_.reset();
      state_ = TrackingState::kLost;
      result.relocalised = false;
      result.reset = true;
      result.collapsed = true;
    } else if (ok) {
      if (state_ == TrackingState::kOk || result.relocalised) {
        velocity_ = current_.cam_from_world * last_.cam_from_world.Inverse();
      }
      state_ = TrackingState::kOk;
      if (result.relocalised) velocity_.reset();
      if (NeedNewKeyframe(mapper_idle)) result.new_keyframes.push_back(CreateKeyframe());
    } else {
      velocity_.reset();
      if (state_ == TrackingState::kOk) {
        state_ = TrackingState::kLost;
        lost_since_ns_ = t_ns;
      }
      const bool lost_long =
          options_.new_map_after_lost_s > 0.0 &&
          NsToSeconds(t_ns - lost_since_ns_) >= options_.new_map_after_lost_s;
      result.reset = young || lost_long;
    }
  }
  result.state = state_;
  result.cam_from_world = current_.cam_from_world;
  result.inliers = current_.InlierCount();
  if (state_ == TrackingState::kOk) {
    last_ = current_;
    last_reference_ = reference_keyframe_;
    if (const Keyframe* ref = map_->keyframe(last_reference_)) {
      last_from_reference_ = current_.cam_from_world * ref->cam_from_world.Inverse();
    }
  }
  result.track_ms = stopwatch.ElapsedMs();
  return result;
}

int Tracker::OptimizeCurrentPose() {
  std::vector<PoseObservation> observations;
  std::vector<int> keypoint_of;
  for (size_t i = 0; i < current_.points.size(); ++i) {
    const MapPoint* p =
        current_.points[i] == kNoId ? nullptr : map_->point(current_.points[i]);
    if (p == nullptr) {
      current_.points[i] = kNoId;
      continue;
    }
    const int level = current_.features.level(static_cast<int>(i));
    observations.push_back(
        {p->position, current_.features.pixels[i], map_->pyramid().inv_sigma2[level]});
    keypoint_of.push_back(static_cast<int>(i));
  }
  if (observations.size() < 3) return 0;
  std::vector<bool> inlier;
  OptimizePose(options_.pose, camera_, observations, &current_.cam_from_world, &inlier);
  int inliers = 0;
  for (size_t k = 0; k < keypoint_of.size(); ++k) {
    const size_t i = static_cast<size_t>(keypoint_of[k]);
    if (inlier[k]) {
      current_.outlier[i] = false;
      ++inliers;
    } else {
      // Outliers are dropped from this frame (ORB-SLAM: "discard outliers").
      current_.points[i] = kNoId;
      current_.outlier[i] = false;
    }
  }
  return inliers;
}

double Tracker::MedianTrackedDepth() const {
  std::vector<double> depths;
  for (PointId id : current_.points) {
    const MapPoint* p = id == kNoId ? nullptr : map_->point(id);
    if (p != nullptr) depths.push_back((current_.cam_from_world * p->position).z());
  }
  if (depths.empty()) return 0.0;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return depths[depths.size() / 2];
}

bool Tracker::TrackWithMotionModel() {
  current_.cam_from_world = *velocity_ * last_.cam_from_world;
  current_.ResetMatches();
  const MatchImage image{&current_.features, current_.cam_from_world, &current_.points};
  int matches = matcher_.SearchByProjection(*map_, image, last_.features, last_.points,
                                            last_.outlier, options_.projection_radius_px);
  if (matches < 20) {
    current_.ResetMatches();
    matches =
        matcher_.SearchByProjection(*map_, image, last_.features, last_.points,
                                    last_.outlier, 2.0 * options_.projection_radius_px);
  }
  if (matches < 20) return false;
  return OptimizeCurrentPose() >= 10;
}

bool Tracker::TrackReferenceKeyframe() {
  const Keyframe* reference = map_->keyframe(reference_keyframe_);
  if (reference == nullptr) return false;
  ComputeBow(&current_.features);
  current_.ResetMatches();
  OrbMatcher bow_matcher(camera_, map_->pyramid(), OrbMatcher::Options{0.7, true});
  const MatchImage image{&current_.features, last_.cam_from_world, &current_.points};
  if (bow_matcher.SearchByBow(*map_, *reference, image) < 15) return false;
  current_.cam_from_world = last_.cam_from_world;
  return OptimizeCurrentPose() >= 10;
}

void Tracker::UpdateLocalMap() {
  // Local keyframes: those sharing points with the frame, plus their best
  // covisible neighbours, children and parent (ORB-SLAM's UpdateLocalKeyFrames).
  std::map<KeyframeId, int> votes;
  for (PointId id : current_.points) {
    const MapPoint* p = id == kNoId ? nullptr : map_->point(id);
    if (p == nullptr) continue;
    for (const auto& [kf, index] : p->observations) ++votes[kf];
  }
  if (votes.empty()) return;
  std::set<KeyframeId> local;
  KeyframeId best = kNoId;
  int best_votes = 0;
  for (const auto& [kf, n] : votes) {
    local.insert(kf);
    if (n > best_votes) {
      best_votes = n;
      best = kf;
    }
  }
  const std::vector<KeyframeId> first_ring(local.begin(), local.end());
  for (KeyframeId id : first_ring) {
    if (local.size() > 80) break;
    const Keyframe* kf = map_->keyframe(id);
    for (KeyframeId n : kf->BestCovisible(10)) local.insert(n);
    for (KeyframeId c : kf->children) local.insert(c);
    if (kf->parent != kNoId) local.insert(kf->parent);
  }
  reference_keyframe_ = best;
  current_.reference_keyframe = best;
  local_keyframes_.assign(local.begin(), local.end());
  // Sorted and unique, gathered in a vector (thousands of points per frame:
  // a tree node each cost more than the sort).
  local_points_.clear();
  for (KeyframeId id : local_keyframes_) {
    const Keyframe* kf = map_->keyframe(id);
    if (kf == nullptr) continue;
    for (PointId p : kf->points) {
      if (p != kNoId) local_points_.push_back(p);
    }
  }
  std::sort(local_points_.begin(), local_points_.end());
  local_points_.erase(std::unique(local_points_.begin(), local_points_.end()),
                      local_points_.end());
}

bool Tracker::TrackLocalMap() {
  UpdateLocalMap();
  std::vector<PointId> matched;
  for (PointId id : current_.points) {
    if (id == kNoId) continue;
    matched.push_back(id);
    if (MapPoint* p = map_->point(id)) ++p->visible;
  }
  std::sort(matched.begin(), matched.end());
  // Local points not matched yet, in ascending id order.
  std::vector<PointId> candidates;
  std::set_difference(local_points_.begin(), local_points_.end(), matched.begin(),
                      matched.end(), std::back_inserter(candidates));
  const MatchImage image{&current_.features, current_.cam_from_world, &current_.points};
  matcher_.SearchLocalPoints(map_, image, candidates, relocalised_recently_ ? 5.0 : 1.0);
  const int inliers = OptimizeCurrentPose();
  for (PointId id : current_.points) {
    if (id == kNoId) continue;
    if (MapPoint* p = map_->point(id)) ++p->found;
  }
  const bool recent =
      current_.index <
      last_relocalisation_frame_ + static_cast<uint64_t>(options_.keyframe_max_frames);
  relocalised_recently_ = false;
  return inliers >= (recent && last_relocalisation_frame_ > 0
                         ? options_.min_inliers_after_reloc
                         : options_.min_inliers);
}

bool Tracker::NeedNewKeyframe(bool mapper_idle) const {
  const size_t keyframes = map_->KeyframeCount();
  const uint64_t since_reloc = current_.index - last_relocalisation_frame_;
  if (last_relocalisation_frame_ > 0 &&
      since_reloc < static_cast<uint64_t>(options_.keyframe_max_frames) &&
      keyframes > static_cast<size_t>(options_.keyframe_max_frames)) {
    return false;
  }
  const Keyframe* reference = map_->keyframe(reference_keyframe_);
  if (reference == nullptr) return true;
  const int min_observations = keyframes <= 2 ? 2 : 3;
  const int reference_tracked = reference->TrackedPoints(*map_, min_observations);
  const int tracked = current_.InlierCount();
  const uint64_t since_keyframe = current_.index - last_keyframe_frame_;
  const bool c1a = since_keyframe >= static_cast<uint64_t>(options_.keyframe_max_frames);
  const bool c1b =
      since_keyframe >= static_cast<uint64_t>(options_.keyframe_min_frames) &&
      mapper_idle;
  const bool c2 = tracked < options_.keyframe_ratio * reference_tracked && tracked > 15;
  return (c1a || c1b) && c2 && mapper_idle;
}

Keyframe Tracker::KeyframeOf(const Frame& frame, const Rigid3d& cam_from_world) const {
  Keyframe kf;
  kf.frame_index = frame.index;
  kf.t_ns = frame.t_ns;
  kf.cam_from_world = cam_from_world;
  kf.features = frame.features;
  ComputeBow(&kf.features);
  return kf;
}

KeyframeId Tracker::CreateKeyframe() {
  Keyframe kf = KeyframeOf(current_, current_.cam_from_world);
  kf.points = current_.points;  // observations are added by local mapping
  Keyframe& added = map_->AddKeyframe(std::move(kf));
  reference_keyframe_ = added.id;
  current_.reference_keyframe = added.id;
  last_keyframe_frame_ = current_.index;
  return added.id;
}

}  // namespace ptisim::slam
