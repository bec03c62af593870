// Monocular initialisation and relocalisation, the two ways into tracking.

#include <algorithm>
#include <map>
#include <set>

#include <opencv2/calib3d.hpp>

#include "slam/core/check.h"
#include "slam/core/random.h"
#include "slam/frontend/tracker.h"
#include "slam/optim/bundle_adjustment.h"

namespace ptisim::slam {

void Tracker::Initialize(TrackResult* result) {
  if (!init_frame_) {
    if (current_.features.size() > options_.min_init_matches) {
      init_frame_ = current_;
      init_predicted_ = current_.features.pixels;
    }
    return;
  }
  std::vector<int> matches =
      matcher_.SearchForInitialization(init_frame_->features, current_.features,
                                       &init_predicted_, options_.init_window_px);
  std::vector<Eigen::Vector2d> pixels1, pixels2;
  std::vector<int> pair_of;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] < 0) continue;
    pixels1.push_back(init_frame_->features.pixels[i]);
    pixels2.push_back(current_.features.pixels[static_cast<size_t>(matches[i])]);
    pair_of.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(pixels1.size()) < options_.min_init_matches) {
    // Too few matches: start again from this frame (ORB-SLAM does the same).
    init_frame_.reset();
    return;
  }
  TwoViewOptions two_view = options_.two_view;
  two_view.seed = HashCombine(options_.two_view.seed, current_.index);
  const std::optional<TwoViewResult> solution =
      InitializeTwoView(two_view, camera_, pixels1, pixels2);
  if (!solution) return;
  std::vector<int> match_of_init(init_frame_->features.keypoints.size(), -1);
  for (size_t k = 0; k < pair_of.size(); ++k) {
    if (solution->points_cam1[k])
      match_of_init[static_cast<size_t>(pair_of[k])] = matches[pair_of[k]];
  }
  TwoViewResult by_keypoint = *solution;
  by_keypoint.points_cam1.assign(init_frame_->features.keypoints.size(), std::nullopt);
  for (size_t k = 0; k < pair_of.size(); ++k) {
    by_keypoint.points_cam1[static_cast<size_t>(pair_of[k])] = solution->points_cam1[k];
  }
  if (!CreateInitialMap(by_keypoint, match_of_init, result)) {
    init_frame_.reset();
  }
}

bool Tracker::CreateInitialMap(const TwoViewResult& two_view,
                               const std::vector<int>& matches, TrackResult* result) {
  Keyframe first = KeyframeOf(*init_frame_, Rigid3d());  // the world frame
  first.fixed = true;
  Keyframe second = KeyframeOf(current_, two_view.cam2_from_cam1);
  const KeyframeId id1 = map_->AddKeyframe(std::move(first)).id;
  const KeyframeId id2 = map_->AddKeyframe(std::move(second)).id;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] < 0 || !two_view.points_cam1[i]) continue;
    MapPoint& p = map_->AddPoint(*two_view.points_cam1[i], id1);
    map_->AddObservation(p.id, id1, static_cast<int>(i));
    map_->AddObservation(p.id, id2, matches[i]);
    map_->UpdatePointStatistics(p.id);
  }
  map_->UpdateConnections(id1);
  map_->UpdateConnections(id2);

  // Full BA of the two-view map (first keyframe fixed, scale free).
  BaProblem problem;
  std::vector<PointId> point_ids;
  problem.cam_from_world = {map_->keyframe(id1)->cam_from_world,
                            map_->keyframe(id2)->cam_from_world};
  problem.camera_fixed = {true, false};
  for (const auto& [pid, p] : map_->points()) {
    const int index = static_cast<int>(problem.points_world.size());
    problem.points_world.push_back(p.position);
    point_ids.push_back(pid);
    int camera = 0;
    for (KeyframeId kf_id : {id1, id2}) {
      const Keyframe* kf = map_->keyframe(kf_id);
      const int k = p.observations.at(kf_id);
      problem.observations.push_back({camera++, index,
                                      kf->features.pixels[static_cast<size_t>(k)],
                                      map_->pyramid().inv_sigma2[kf->features.level(k)]});
    }
  }
  BundleAdjustmentOptions ba;
  ba.remove_outliers_and_refine = false;
  ba.max_iterations = 20;
  BundleAdjust(ba, camera_, &problem);
  map_->keyframe(id2)->cam_from_world = problem.cam_from_world[1];
  for (size_t k = 0; k < point_ids.size(); ++k)
    map_->point(point_ids[k])->position = problem.points_world[k];

  // Scale so that the first keyframe's median depth is 1 (ORB-SLAM).
  const double median_depth = map_->keyframe(id1)->MedianDepth(*map_);
  const int tracked = map_->keyframe(id2)->TrackedPoints(*map_, 1);
  if (median_depth <= 0.0 || tracked < options_.min_init_points) {
    map_->EraseKeyframe(id2);
    for (auto it = map_->points().begin(); it != map_->points().end();) {
      const PointId pid = (it++)->first;
      map_->ErasePoint(pid);
    }
    map_->keyframe(id1)->fixed = false;
    map_->EraseKeyframe(id1);
    return false;
  }
  const double inv = 1.0 / median_depth;
  map_->keyframe(id2)->cam_from_world.translation *= inv;
  for (const auto& [pid, p] : map_->points()) {
    map_->point(pid)->position = p.position * inv;
  }
  for (const auto& [pid, p] : map_->points()) map_->UpdatePointStatistics(pid);

  current_.cam_from_world = map_->keyframe(id2)->cam_from_world;
  current_.points = map_->keyframe(id2)->points;
  current_.outlier.assign(current_.points.size(), false);
  reference_keyframe_ = id2;
  current_.reference_keyframe = id2;
  last_keyframe_frame_ = current_.index;
  local_keyframes_ = {id1, id2};
  state_ = TrackingState::kOk;
  velocity_.reset();
  init_frame_.reset();
  result->initialised = true;
  result->new_keyframes = {id1, id2};
  return true;
}

bool Tracker::RelocalizeInOtherMap(TrackResult* result) {
  if (!options_.relocalise_in_other_maps) return false;
  for (const KeptMap& other : other_maps_) {
    if (other.map->KeyframeCount() == 0) continue;
    Map* const own = map_;
    KeyframeDatabase* const own_database = database_;
    map_ = other.map;
    database_ = other.database;
    const bool found = Relocalize();
    map_ = own;
    database_ = own_database;
    if (!found) continue;
    // Tracking goes on in that map; the frame's matches name its points.
    PTISIM_CHECK(own->KeyframeCount() == 0);
    own->Restore(std::move(*other.map));
    std::swap(*own_database, *other.database);
    other.database->Clear();
    init_frame_.reset();
    result->reactivated_map = other.serial;
    return true;
  }
  return false;
}

bool Tracker::Relocalize() {
  ComputeBow(&current_.features);
  // Candidates: keyframes sharing words, grouped with their covisible
  // neighbours; groups scoring within 75 % of the best (ORB-SLAM's
  // DetectRelocalizationCandidates).
  const std::vector<DatabaseCandidate> found =
      database_->Query(current_.features.bow, [](uint64_t) { return false; });
  if (found.empty()) return false;
  std::map<KeyframeId, double> score;
  for (const DatabaseCandidate& c : found) score[c.id] = c.score;
  const std::vector<KeyframeId> candidates = GroupByCovisibility(*map_, score);

  OrbMatcher bow_matcher(camera_, map_->pyramid(), OrbMatcher::Options{0.75, true});
  for (KeyframeId id : candidates) {
    const Keyframe* kf = map_->keyframe(id);
    if (kf == nullptr) continue;
    current_.ResetMatches();
    const MatchImage image{&current_.features, kf->cam_from_world, &current_.points};
    if (bow_matcher.SearchByBow(*map_, *kf, image) < 15) continue;
    // PnP RANSAC on the BoW matches (OpenCV's EPnP inside RANSAC; its RNG is
    // seeded with a constant, so the result is deterministic).
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> pixels;
    std::vector<int> keypoint_of;
    for (size_t i = 0; i < current_.points.size(); ++i) {
      const MapPoint* p =
          current_.points[i] == kNoId ? nullptr : map_->point(current_.points[i]);
      if (p == nullptr) continue;
      object.emplace_back(p->position.x(), p->position.y(), p->position.z());
      pixels.emplace_back(current_.features.pixels[i].x(),
                          current_.features.pixels[i].y());
      keypoint_of.push_back(static_cast<int>(i));
    }
    cv::Mat k_cv = (cv::Mat_<double>(3, 3) << camera_.fx, 0, camera_.cx, 0, camera_.fy,
                    camera_.cy, 0, 0, 1);
    cv::Mat rvec, tvec;
    std::vector<int> inliers;
    if (!cv::solvePnPRansac(object, pixels, k_cv, cv::noArray(), rvec, tvec, false, 300,
                            4.0f, 0.99, inliers, cv::SOLVEPNP_EPNP) ||
        inliers.size() < 10) {
      continue;
    }
    cv::Mat r_cv;
    cv::Rodrigues(rvec, r_cv);
    Eigen::Matrix3d r;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r(a, b) = r_cv.at<double>(a, b);
    }
    current_.cam_from_world = Rigid3d(
        r, Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)));
    std::vector<bool> is_inlier(keypoint_of.size(), false);
    for (int k : inliers) is_inlier[static_cast<size_t>(k)] = true;
    for (size_t k = 0; k < keypoint_of.size(); ++k) {
      if (!is_inlier[k]) current_.points[static_cast<size_t>(keypoint_of[k])] = kNoId;
    }
    int good = OptimizeCurrentPose();
    if (good < 10) continue;
    if (good < options_.min_inliers_after_reloc) {
      // More matches by projecting the candidate's points (ORB-SLAM).
      const Sim3d pose(1.0, current_.cam_from_world.rotation,
                       current_.cam_from_world.translation);
      std::vector<PointId> kf_points;
      for (PointId p : kf->points) {
        if (p != kNoId) kf_points.push_back(p);
      }
      matcher_.SearchBySim3Projection(*map_, current_.features, pose, kf_points,
                                      &current_.points, 10.0);
      good = OptimizeCurrentPose();
    }
    if (good >= options_.min_inliers_after_reloc) {
      last_relocalisation_frame_ = current_.index;
      relocalised_recently_ = true;
      return true;
    }
  }
  return false;
}

}  // namespace ptisim::slam
