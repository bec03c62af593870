#include "slam/pipeline/semantic_mapper.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/time.h"

namespace ptisim::slam {

DepthWindow ParseDepthWindow(const std::string& name) {
  if (name == "sliding") return DepthWindow::kSliding;
  if (name == "long_term") return DepthWindow::kLongTerm;
  throw InputError(InputLocation{"", 0, 0, "semantic.depth_window"},
                   "unknown depth window '" + name + "' (expected sliding or long_term)");
}

const char* DepthWindowName(DepthWindow window) {
  return window == DepthWindow::kSliding ? "sliding" : "long_term";
}

GeoSource ParseGeoSource(const std::string& name) {
  if (name == "algorithm1") return GeoSource::kAlgorithm1;
  if (name == "object_map") return GeoSource::kObjectMap;
  throw InputError(
      InputLocation{"", 0, 0, "semantic.geo_source"},
      "unknown geo source '" + name + "' (expected algorithm1 or object_map)");
}

const char* GeoSourceName(GeoSource source) {
  return source == GeoSource::kAlgorithm1 ? "algorithm1" : "object_map";
}

bool SemanticOptions::Check() const {
  return !segment_class.empty() && window >= 2 && long_term_keyframes >= 1 &&
         min_baseline_x_depth >= 0.0 && segment_margin_px >= -1 &&
         min_prior_points >= 1 && cluster_tolerance_x_depth > 0.0 &&
         min_cluster_share >= 0.0 && roi.Check() && depth.Check() &&
         positioning.Check() && objects.Check() && matching.Check() &&
         gnss_prior.Check() && geo.Check();
}

SemanticMapper::SemanticMapper(const Camera& camera, const SemanticOptions& options,
                               const Map* map, std::optional<Survey> survey,
                               const GnssLog* gnss)
    : camera_(camera),
      pinhole_(camera),
      options_(options),
      map_(map),
      survey_(std::move(survey)),
      gnss_(gnss),
      objects_(options.objects) {
  PTISIM_CHECK(options_.Check());
  pinhole_.k1 = pinhole_.k2 = pinhole_.p1 = pinhole_.p2 = pinhole_.k3 = 0.0;
  if (camera_.HasDistortion()) {
    const cv::Mat k = (cv::Mat_<double>(3, 3) << camera.fx, 0.0, camera.cx, 0.0,
                       camera.fy, camera.cy, 0.0, 0.0, 1.0);
    const cv::Mat d =
        (cv::Mat_<double>(1, 5) << camera.k1, camera.k2, camera.p1, camera.p2, camera.k3);
    cv::initUndistortRectifyMap(k, d, cv::Mat(), k, cv::Size(camera.width, camera.height),
                                CV_32FC1, undistort_x_, undistort_y_);
  }
  if (survey_) survey_enu_.emplace(survey_->origin);
  StartGeo();
}

void SemanticMapper::StartGeo() {
  if (!survey_) return;
  geo_.emplace(options_.geo, *survey_);
  association_.emplace(*survey_, options_.segment_class, options_.matching,
                       options_.gnss_prior);
}

std::optional<Sim3d> SemanticMapper::EnuFromSlam() const {
  if (options_.geo_source == GeoSource::kObjectMap) return object_map_fit_;
  return geo_ ? geo_->enu_from_slam() : std::nullopt;
}

void SemanticMapper::Undistort(cv::Mat* gray, cv::Mat* mask) const {
  if (undistort_x_.empty()) return;
  cv::Mat g, m;
  cv::remap(*gray, g, undistort_x_, undistort_y_, cv::INTER_LINEAR);
  cv::remap(*mask, m, undistort_x_, undistort_y_, cv::INTER_NEAREST);
  *gray = g;
  *mask = m;
}

ObjectMap::PoseLookup SemanticMapper::Lookup() const {
  // Called with the map locked by the caller.
  return [this](uint64_t keyframe) -> std::optional<Rigid3d> {
    const std::optional<Rigid3d> cam_from_world = map_->KeyframePose(keyframe);
    if (!cam_from_world) return std::nullopt;
    return cam_from_world->Inverse();
  };
}

bool SemanticMapper::Process(SemanticKeyframe keyframe) {
  segmentation_ms_.push_back(keyframe.segmentation_ms);
  WindowKeyframe w;
  w.id = keyframe.id;
  w.t_ns = keyframe.t_ns;
  w.gray = keyframe.gray;
  w.mask = keyframe.mask;
  Undistort(&w.gray, &w.mask);
  {
    auto lock = map_->Lock();
    const Keyframe* kf = map_->keyframe(keyframe.id);
    w.scene_depth = kf != nullptr ? kf->MedianDepth(*map_) : -1.0;
    if (kf != nullptr) {
      w.centre = kf->Center();
      for (int i = 0; i < kf->features.size(); ++i) {
        const MapPoint* p = map_->point(kf->points[i]);
        if (p == nullptr) continue;
        const double z = (kf->cam_from_world * p->position).z();
        if (z > 0.0) w.sparse.push_back({kf->features.pixels[i], z});
      }
    }
  }
  // A keyframe without map points (rare) borrows its predecessor's depth.
  if (w.scene_depth <= 0.0)
    w.scene_depth = window_.empty() ? 1.0 : window_.back().scene_depth;
  // Our choice: the paper's keyframes came about every 0.65 s (Table 8), some
  // 0.2 m apart at its 1-3.8 m range; ORB-SLAM's insertion here (before
  // culling) comes several times as often, and a batch of near-coincident
  // views cannot reach eq. 8's final uncertainty. So the window takes a
  // keyframe only once the camera has moved min_baseline_x_depth x the scene
  // depth from the last one it took.
  if (!window_.empty() && (w.centre - window_.back().centre).norm() <
                              options_.min_baseline_x_depth * w.scene_depth) {
    ++keyframes_skipped_;
    return false;
  }
  window_.push_back(std::move(w));
  if (!BatchReady()) return false;
  RunBatch();
  if (options_.depth_window == DepthWindow::kSliding) {
    window_.pop_front();
  } else {
    // Long-term ablation: the newest keyframe becomes the next reference.
    window_.erase(window_.begin(), window_.end() - 1);
  }
  return true;
}

bool SemanticMapper::BatchReady() const {
  if (options_.depth_window == DepthWindow::kSliding)
    return static_cast<int>(window_.size()) >= options_.window;
  return static_cast<int>(window_.size()) >= options_.long_term_keyframes + 1;
}

void SemanticMapper::RunBatch() {
  const Stopwatch total;
  BatchRecord record;
  record.batch = next_batch_++;
  const WindowKeyframe& ref = window_.front();
  record.reference = ref.id;
  record.t_ns = ref.t_ns;
  record.keyframes = static_cast<int>(window_.size());

  DepthView reference;
  std::vector<DepthView> later;
  WindowViews(&record, &reference, &later);
  if (reference.gray.empty() || later.empty()) {
    record.total_ms = total.ElapsedMs();
    map_batches_.insert(batches_.size());
    batches_.push_back(std::move(record));
    return;
  }

  // Grid RoIs of the reference; those touching the border only count
  // (Section 4.4). Depth is restored for the segmented area (Section 3.1) of
  // each RoI, grown by `segment_margin_px` so that edge pixels, whose
  // gradient straddles the boundary, count: the RoI's other pixels are
  // background (sky, steel, ground) at other depths that would only pull the
  // centroid away (our reading; the grid still groups the pixels into objects
  // and bridges the voids).
  const std::vector<GridRoi> rois = ExtractGridRois(ref.mask, options_.roi);
  const cv::Mat depth_mask = DepthMask(ref, rois);
  const Stopwatch depth_clock;
  const std::vector<double> prior = PriorDepths(ref, rois, depth_mask);
  const std::vector<DepthPixel> pixels =
      RestoreDepths(reference, later, rois, depth_mask, prior, &record);
  record.depth_ms = depth_clock.ElapsedMs();

  // Within-batch positioning per RoI (Section 3.2.2).
  const Stopwatch positioning_clock;
  std::vector<BatchObject> batch_objects;
  std::vector<size_t> record_of;  // batch object -> record.objects index
  PositionRois(rois, pixels, prior, &record, &batch_objects, &record_of);
  record.positioning_ms = positioning_clock.ElapsedMs();

  // Association and fusion (Section 3.2.3, eq. 2-3), after re-expressing the
  // map's objects through the current keyframe poses.
  const Rigid3d world_from_reference = reference.cam_from_world.Inverse();
  record.world_from_reference = world_from_reference;
  {
    auto lock = map_->Lock();
    objects_.Refresh(Lookup());
  }
  const ObjectMap::BatchResult result = objects_.AddBatch(
      record.batch, ref.id, world_from_reference, pinhole_, batch_objects);
  for (size_t i = 0; i < batch_objects.size(); ++i) {
    const int id = result.object_ids[i];
    record.objects[record_of[i]].object_id = id;
    if (id > 0) clouds_.push_back({ref.id, id, batch_objects[i].points_ref});
  }
  UpdateGeo(record, world_from_reference);
  record.total_ms = total.ElapsedMs();
  map_batches_.insert(batches_.size());
  batches_.push_back(std::move(record));
}

void SemanticMapper::WindowViews(BatchRecord* record, DepthView* reference,
                                 std::vector<DepthView>* later) const {
  const WindowKeyframe& ref = window_.front();
  auto lock = map_->Lock();
  for (const WindowKeyframe& k : window_) {
    const std::optional<Rigid3d> pose = map_->KeyframePose(k.id);
    if (!pose) continue;  // lost to a reset: the batch goes without it
    DepthView view{k.gray, *pose};
    record->keyframe_t_ns.push_back(k.t_ns);
    if (&k == &ref) {
      *reference = view;
    } else {
      later->push_back(view);
    }
  }
}

std::vector<DepthPixel> SemanticMapper::RestoreDepths(const DepthView& reference,
                                                      const std::vector<DepthView>& later,
                                                      const std::vector<GridRoi>& rois,
                                                      const cv::Mat& depth_mask,
                                                      const std::vector<double>& prior,
                                                      BatchRecord* record) const {
  if (cv::countNonZero(depth_mask) == 0) return {};
  cv::Mat prior_depth(depth_mask.size(), CV_32F, cv::Scalar(window_.front().scene_depth));
  for (size_t r = 0; r < rois.size(); ++r) prior_depth.setTo(prior[r], rois[r].mask);
  return EstimateDepths(pinhole_, reference, later, depth_mask, prior_depth,
                        options_.depth, &record->depth_stats);
}

cv::Mat SemanticMapper::DepthMask(const WindowKeyframe& ref,
                                  const std::vector<GridRoi>& rois) const {
  cv::Mat segmented = ref.mask != 0;
  if (options_.segment_margin_px > 0) {
    const int k = 2 * options_.segment_margin_px + 1;
    cv::dilate(segmented, segmented, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  }
  cv::Mat roi_union = cv::Mat::zeros(ref.mask.size(), CV_8UC1);
  for (const GridRoi& roi : rois) {
    if (!roi.touches_border) roi_union.setTo(255, roi.mask);
  }
  cv::Mat depth_mask;
  if (options_.segment_margin_px >= 0) {
    cv::bitwise_and(roi_union, segmented, depth_mask);
  } else {
    depth_mask = roi_union;  // the whole RoI cells
  }
  return depth_mask;
}

void SemanticMapper::PositionRois(const std::vector<GridRoi>& rois,
                                  const std::vector<DepthPixel>& pixels,
                                  const std::vector<double>& prior, BatchRecord* record,
                                  std::vector<BatchObject>* batch_objects,
                                  std::vector<size_t>* record_of) const {
  for (size_t roi_index = 0; roi_index < rois.size(); ++roi_index) {
    const GridRoi& roi = rois[roi_index];
    BatchObjectRecord r;
    r.roi_centre_px = roi.centre_px;
    r.roi_cells = static_cast<int>(roi.cells.size());
    r.touches_border = roi.touches_border;
    if (roi.touches_border) {
      record->objects.push_back(r);
      continue;
    }
    std::vector<Eigen::Vector3d> points;
    for (const DepthPixel& p : pixels) {
      if (roi.mask.at<uint8_t>(p.pixel.y(), p.pixel.x()) != 0)
        points.push_back(p.point_ref);
    }
    // Our addition to Section 3.2.2: strings that overlap in the image share
    // a RoI; their clouds lie apart in depth and are positioned separately.
    std::vector<std::vector<Eigen::Vector3d>> clusters =
        SplitClusters(points, options_.cluster_tolerance_x_depth * prior[roi_index],
                      options_.positioning.min_points, options_.min_cluster_share);
    if (clusters.empty()) {
      r.depth_points = static_cast<int>(points.size());
      record->objects.push_back(r);
      continue;
    }
    for (std::vector<Eigen::Vector3d>& cluster : clusters) {
      BatchObjectRecord c = r;
      c.depth_points = static_cast<int>(cluster.size());
      for (const Eigen::Vector3d& p : cluster) c.raw_centroid_ref += p;
      c.raw_centroid_ref /= static_cast<double>(cluster.size());
      if (std::optional<PositionedObject> o =
              PositionObject(cluster, options_.positioning)) {
        c.weight = static_cast<int>(o->inliers.size());
        c.centroid_ref = o->centroid;
        BatchObject b;
        b.centroid_ref = o->centroid;
        b.points_ref = std::move(o->inliers);
        b.roi = roi;
        b.weight = c.weight;
        batch_objects->push_back(std::move(b));
        record_of->push_back(record->objects.size());
      }
      record->objects.push_back(c);
    }
  }
}

// d_ini of eq. 5 per RoI (our choice): the paper fixes it at 3 m for its
// 1-3.8 m range; here the sparse map says how far each object is. A RoI whose
// segmented pixels cover too few map points falls back to the keyframe's
// median depth, which the background can dominate.
std::vector<double> SemanticMapper::PriorDepths(const WindowKeyframe& reference,
                                                const std::vector<GridRoi>& rois,
                                                const cv::Mat& depth_mask) const {
  std::vector<double> prior(rois.size(), reference.scene_depth);
  for (size_t r = 0; r < rois.size(); ++r) {
    if (rois[r].touches_border) continue;
    std::vector<double> depths;
    for (const auto& [pixel, z] : reference.sparse) {
      const int x = static_cast<int>(std::lround(pixel.x()));
      const int y = static_cast<int>(std::lround(pixel.y()));
      if (x < 0 || y < 0 || x >= depth_mask.cols || y >= depth_mask.rows) continue;
      if (depth_mask.at<uint8_t>(y, x) != 0 && rois[r].mask.at<uint8_t>(y, x) != 0)
        depths.push_back(z);
    }
    if (static_cast<int>(depths.size()) < options_.min_prior_points) continue;
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    prior[r] = depths[depths.size() / 2];
  }
  return prior;
}

void SemanticMapper::UpdateGeo(const BatchRecord& record,
                               const Rigid3d& world_from_reference) {
  if (!geo_) return;
  const std::optional<std::map<int, int>> survey_of_object =
      Reassociate(window_.back().t_ns);
  if (!survey_of_object || options_.geo_source == GeoSource::kObjectMap) return;

  const std::vector<MappedObject>& objects = objects_.objects();
  GeoObservation observation;
  observation.t_s = NsToSeconds(record.t_ns);
  observation.world_from_reference = world_from_reference;
  for (const BatchObjectRecord& r : record.objects) {
    if (r.object_id == 0) continue;
    const auto it = survey_of_object->find(r.object_id);
    if (it == survey_of_object->end()) continue;
    const MappedObject* fused = nullptr;
    for (const MappedObject& o : objects)
      if (o.id == r.object_id) fused = &o;
    if (fused == nullptr) continue;
    observation.objects.push_back(
        {it->second, world_from_reference * r.centroid_ref, fused->centroid_world});
  }
  geo_->AddObservation(observation);
}

std::optional<std::map<int, int>> SemanticMapper::Reassociate(TimestampNs t_ns) {
  const std::vector<MappedObject>& objects = objects_.objects();
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> slam_world;
  for (const MappedObject& o : objects) {
    ids.push_back(o.id);
    slam_world.push_back(o.centroid_world);
  }
  const auto current_id = [this](int id) { return objects_.CurrentId(id); };
  std::optional<GnssEvidence> gnss;
  if (gnss_ != nullptr && options_.gnss_prior.enabled && !gnss_->empty())
    gnss = Evidence(t_ns);
  const int withdrawals = association_->withdrawals();
  if (association_->Update(ids, slam_world, current_id, gnss ? &*gnss : nullptr)) {
    // Algorithm 1's history, and the object-map fit, were made under pairs
    // that no longer hold.
    ++association_changes_;
    if (association_->withdrawals() > withdrawals) {
      ++association_withdrawals_;
      last_withdrawal_ = association_->last_withdrawal();
    }
    geo_.emplace(options_.geo, *survey_);
    object_map_fit_.reset();
  }
  if (!association_->match().ok()) return std::nullopt;
  std::map<int, int> survey_of_object = association_->SurveyOfObject(current_id);
  if (options_.geo_source == GeoSource::kObjectMap) {
    std::vector<Eigen::Vector3d> from, to;
    for (const MappedObject& o : objects) {
      const auto it = survey_of_object.find(o.id);
      if (it == survey_of_object.end()) continue;
      from.push_back(o.centroid_world);
      to.push_back(survey_->objects[it->second].enu_m);
    }
    if (from.size() >= 3) object_map_fit_ = FitSim3(from, to);
  }
  return survey_of_object;
}

GnssEvidence SemanticMapper::Evidence(TimestampNs t_ns) {
  // Each fix is converted once; the log only grows.
  const std::vector<GnssFix> fixes = gnss_->Until(t_ns);
  for (size_t k = gnss_enu_.size(); k < fixes.size(); ++k) {
    gnss_enu_.push_back(fixes[k]);
    gnss_enu_.back().enu_m = survey_enu_->FromWgs84(fixes[k].wgs84);
  }
  GnssEvidence evidence;
  evidence.fixes.assign(gnss_enu_.begin(), gnss_enu_.begin() + fixes.size());
  auto lock = map_->Lock();
  for (const auto& [id, keyframe] : map_->keyframes())
    if (keyframe.t_ns <= t_ns)
      evidence.camera_world.push_back({keyframe.t_ns, keyframe.Center()});
  return evidence;
}

void SemanticMapper::Refresh() {
  auto lock = map_->Lock();
  objects_.Refresh(Lookup());
}

SemanticMapper::MapObjects SemanticMapper::StartMap() {
  // The map's batch records keep their objects' ids as they stand now.
  for (size_t b : map_batches_) {
    for (BatchObjectRecord& r : batches_[b].objects)
      r.object_id = objects_.CurrentId(r.object_id);
  }
  MapObjects kept{std::move(objects_), std::move(clouds_), std::move(map_batches_)};
  map_batches_.clear();
  window_.clear();
  objects_ = ObjectMap(options_.objects);
  clouds_.clear();
  object_map_fit_.reset();
  StartGeo();
  return kept;
}

void SemanticMapper::AbsorbMap(MapObjects other, TimestampNs t_ns) {
  // A cloud names the object it fused into then; that one may live on as another.
  for (BoundCloud& cloud : other.clouds)
    cloud.object_id = other.objects.CurrentId(cloud.object_id);
  for (size_t b : other.batches) {
    for (BatchObjectRecord& r : batches_[b].objects)
      r.object_id = other.objects.CurrentId(r.object_id);
  }
  const std::map<int, int> new_id = objects_.Absorb(std::move(other.objects));
  const auto renamed = [&](int id) {
    const auto it = new_id.find(id);
    return it == new_id.end() ? 0 : it->second;
  };
  for (size_t b : other.batches) {
    for (BatchObjectRecord& r : batches_[b].objects) r.object_id = renamed(r.object_id);
    map_batches_.insert(b);
  }
  for (BoundCloud& cloud : other.clouds) {
    cloud.object_id = renamed(cloud.object_id);
    clouds_.push_back(std::move(cloud));
  }
  Refresh();
  if (geo_) Reassociate(t_ns);
}

SemanticSnapshot SemanticMapper::Snapshot() const {
  SemanticSnapshot s;
  s.batches = batches_;
  s.segmentation_ms = segmentation_ms_;
  s.pending_candidates = objects_.pending_candidates();
  s.culled = static_cast<int>(objects_.culled_ids().size());
  s.keyframes_skipped = keyframes_skipped_;
  s.object_class = options_.segment_class;
  if (association_) s.match = association_->match();
  s.association_changes = association_changes_;
  s.association_withdrawals = association_withdrawals_;
  s.last_withdrawal = last_withdrawal_;
  s.enu_from_slam = EnuFromSlam();
  s.geo_refined = geo_ && geo_->refined();
  std::map<int, int> survey_of_object;
  if (association_)
    survey_of_object =
        association_->SurveyOfObject([this](int id) { return objects_.CurrentId(id); });
  // Objects merged since a batch named them live on under another id.
  auto lock = map_->Lock();
  // Those of a map that was not merged into this one name none of its objects.
  for (size_t n = 0; n < s.batches.size(); ++n) {
    BatchRecord& b = s.batches[n];
    if (const std::optional<Rigid3d> pose = map_->KeyframePose(b.reference))
      b.world_from_reference = pose->Inverse();
    const bool here = map_batches_.count(n) != 0;
    for (BatchObjectRecord& r : b.objects)
      r.object_id = here ? objects_.CurrentId(r.object_id) : 0;
  }
  for (const MappedObject& o : objects_.objects()) {
    ObjectSnapshot snapshot;
    snapshot.object = o;
    const auto it = survey_of_object.find(o.id);
    if (it != survey_of_object.end()) snapshot.survey_index = it->second;
    for (const BoundCloud& c : clouds_) {
      if (objects_.CurrentId(c.object_id) != o.id) continue;
      const std::optional<Rigid3d> cam_from_world = map_->KeyframePose(c.reference);
      if (!cam_from_world) continue;
      const Rigid3d world_from_cam = cam_from_world->Inverse();
      for (const Eigen::Vector3d& p : c.points_ref)
        snapshot.cloud_world.push_back(world_from_cam * p);
    }
    s.objects.push_back(std::move(snapshot));
  }
  return s;
}

}  // namespace ptisim::slam
