#include "slam/pipeline/system.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {

namespace {
constexpr PipelineMode kPipelineModes[] = {PipelineMode::kLockstep,
                                           PipelineMode::kRealtime};
}  // namespace

std::vector<std::string> PipelineModeNames() {
  std::vector<std::string> names;
  for (PipelineMode mode : kPipelineModes) names.push_back(PipelineModeName(mode));
  return names;
}

PipelineMode ParsePipelineMode(const std::string& name) {
  for (PipelineMode mode : kPipelineModes)
    if (name == PipelineModeName(mode)) return mode;
  throw InputError(InputLocation{"", 0, 0, "mode"},
                   "unknown mode '" + name + "' (expected one of " +
                       JoinChoices(PipelineModeNames()) + ")");
}

const char* PipelineModeName(PipelineMode mode) {
  return mode == PipelineMode::kLockstep ? "lockstep" : "realtime";
}

bool SystemOptions::Check() const {
  return tracker.Check() && mapper.Check() && loop.Check() && semantic.Check() &&
         queue_capacity > 0 && atlas_min_keyframes >= 1;
}

System::System(const Camera& camera, const SystemOptions& options,
               std::shared_ptr<const Vocabulary> vocabulary,
               std::shared_ptr<Segmenter> segmenter, std::optional<Survey> survey)
    : camera_(camera),
      options_(options),
      vocabulary_(std::move(vocabulary)),
      map_(ScalePyramid::Make(options.tracker.orb.num_levels,
                              options.tracker.orb.scale_factor)),
      tracker_(camera, options.tracker, vocabulary_.get(), &database_, &map_),
      mapper_(camera, options.mapper, &map_, &database_),
      loop_closer_(camera, options.loop, &database_, &map_),
      mapping_queue_(static_cast<size_t>(options.queue_capacity)),
      loop_queue_(static_cast<size_t>(options.queue_capacity)),
      segmenter_(std::move(segmenter)),
      segmentation_queue_(static_cast<size_t>(options.queue_capacity)),
      semantic_queue_(static_cast<size_t>(options.queue_capacity)) {
  PTISIM_CHECK(options_.Check());
  PTISIM_CHECK(vocabulary_ != nullptr && !vocabulary_->empty());
  mapping_thread_ = std::thread([this] { MappingLoop(); });
  loop_thread_ = std::thread([this] { LoopClosingLoop(); });
  if (segmenter_ != nullptr && options_.semantic.enabled) {
    semantic_ = std::make_unique<SemanticMapper>(camera_, options_.semantic, &map_,
                                                 std::move(survey), &gnss_);
    segmentation_thread_ = std::thread([this] { SegmentationLoop(); });
    semantic_thread_ = std::thread([this] { SemanticLoop(); });
  }
}

System::~System() { Finish(); }

std::vector<System::SegmentationJob> System::SemanticJobsOf(const TrackResult& result,
                                                            const cv::Mat& gray) {
  std::vector<SegmentationJob> jobs;
  if (semantic_ == nullptr) return jobs;
  // A keyframe's own image: initialisation makes one of an earlier frame.
  recent_gray_.push_back({result.frame_index, gray.clone()});
  while (recent_gray_.size() > kRecentFrames) recent_gray_.pop_front();
  auto lock = map_.Lock();
  for (KeyframeId id : result.new_keyframes) {
    const Keyframe* kf = map_.keyframe(id);
    if (kf == nullptr) continue;
    for (const auto& [index, image] : recent_gray_) {
      if (index == kf->frame_index)
        jobs.push_back({id, SegmentationInput{kf->frame_index, kf->t_ns, image}});
    }
  }
  return jobs;
}

void System::MappingLoop() {
  while (std::optional<QueuedKeyframe> keyframe = mapping_queue_.Pop()) {
    mapper_busy_ = true;
    const LocalMapper::Result r =
        mapper_.Process(keyframe->id, mapping_queue_.Size() > 0);
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      stats_.mapping_ms.push_back(r.total_ms);
      if (r.ran_ba) stats_.local_ba_ms.push_back(r.ba_ms);
      if (r.scale_anchored) ++stats_.scale_anchored_bas;
    }
    mapper_busy_ = false;
    if (options_.loop_closing) {
      loop_queue_.Push(std::move(*keyframe));
    } else {
      FinishKeyframe(std::move(*keyframe));
    }
  }
}

void System::LoopClosingLoop() {
  while (std::optional<QueuedKeyframe> keyframe = loop_queue_.Pop()) {
    const LoopCloser::Result r = loop_closer_.Process(keyframe->id, KeptMaps());
    if (r.merged_map != 0) AbsorbObjects(r.merged_map, r.t_ns);
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      stats_.loop_ms.push_back(r.ms);
      if (r.closed) {
        ++stats_.loops_closed;
        stats_.loop_closures.push_back(r);
      }
      if (r.merged_map != 0) {
        ++stats_.merges;
        stats_.map_merges.push_back(r);
      }
    }
    FinishKeyframe(std::move(*keyframe));
  }
}

void System::FinishKeyframe(QueuedKeyframe keyframe) {
  if (keyframe.semantic_job) PushSemantic({std::move(*keyframe.semantic_job)});
  std::lock_guard<std::mutex> lock(idle_mutex_);
  --in_flight_;
  idle_cv_.notify_all();
}

void System::SegmentationLoop() {
  while (std::optional<SegmentationJob> job = segmentation_queue_.Pop()) {
    SemanticKeyframe keyframe;
    keyframe.id = job->id;
    keyframe.t_ns = job->input.t_ns;
    keyframe.gray = job->input.gray;
    const Stopwatch clock;
    keyframe.mask = segmenter_->Segment(job->input);
    keyframe.segmentation_ms = clock.ElapsedMs();
    PTISIM_CHECK(keyframe.mask.type() == CV_8UC1 &&
                 keyframe.mask.size() == keyframe.gray.size());
    semantic_queue_.Push(std::move(keyframe));
  }
}

void System::SemanticLoop() {
  while (std::optional<SemanticKeyframe> keyframe = semantic_queue_.Pop()) {
    {
      std::lock_guard<std::mutex> lock(semantic_mutex_);
      semantic_->Process(std::move(*keyframe));
      const std::optional<Sim3d> enu_from_slam = semantic_->EnuFromSlam();
      std::lock_guard<std::mutex> geo_lock(geo_mutex_);
      enu_from_slam_ = enu_from_slam;
    }
    std::lock_guard<std::mutex> lock(idle_mutex_);
    --semantic_in_flight_;
    idle_cv_.notify_all();
  }
}

void System::WaitIdle() {
  std::unique_lock<std::mutex> lock(idle_mutex_);
  idle_cv_.wait(lock, [&] { return in_flight_ == 0; });
}

void System::WaitSemanticIdle() {
  std::unique_lock<std::mutex> lock(idle_mutex_);
  idle_cv_.wait(lock, [&] { return semantic_in_flight_ == 0; });
}

void System::PushSemantic(const std::vector<SegmentationJob>& jobs) {
  for (const SegmentationJob& job : jobs) {
    {
      std::lock_guard<std::mutex> lock(idle_mutex_);
      ++semantic_in_flight_;
    }
    // Lockstep waits for room; realtime drops what the threads cannot take.
    const bool queued = options_.mode == PipelineMode::kLockstep
                            ? segmentation_queue_.Push(job)
                            : segmentation_queue_.TryPush(job);
    if (!queued) {
      {
        std::lock_guard<std::mutex> lock(idle_mutex_);
        --semantic_in_flight_;
      }
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.semantic_dropped;
    }
  }
}

void System::StartNewMap(bool keep) {
  WaitIdle();
  SemanticMapper::MapObjects objects;
  if (semantic_ != nullptr) {
    WaitSemanticIdle();
    std::lock_guard<std::mutex> lock(semantic_mutex_);
    objects = semantic_->StartMap();
    std::lock_guard<std::mutex> geo_lock(geo_mutex_);
    enu_from_slam_.reset();
  }
  auto lock = map_.Lock();
  if (keep && options_.atlas &&
      map_.KeyframeCount() >= static_cast<size_t>(options_.atlas_min_keyframes)) {
    InactiveMap kept;
    kept.serial = active_serial_;
    kept.map = map_.Detach();
    kept.database = std::move(database_);
    kept.objects = std::move(objects);
    std::lock_guard<std::mutex> atlas_lock(atlas_mutex_);
    inactive_.push_back(std::move(kept));
  }
  map_.Clear();
  database_.Clear();
  mapper_.Reset();
  loop_closer_.Reset();
  tracker_.Reset();
  active_serial_ = next_serial_++;
}

std::vector<KeptMap> System::KeptMaps() {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  std::vector<KeptMap> kept;
  for (InactiveMap& m : inactive_) kept.push_back({m.serial, m.map.get(), &m.database});
  return kept;
}

std::list<System::InactiveMap>::iterator System::FindInactive(int serial) {
  const auto it = std::find_if(inactive_.begin(), inactive_.end(),
                               [&](const InactiveMap& m) { return m.serial == serial; });
  PTISIM_CHECK(it != inactive_.end());
  return it;
}

System::InactiveMap System::TakeInactive(int serial) {
  std::lock_guard<std::mutex> lock(atlas_mutex_);
  const auto it = FindInactive(serial);
  InactiveMap taken = std::move(*it);
  inactive_.erase(it);
  return taken;
}

void System::JoinObjects(SemanticMapper::MapObjects objects, TimestampNs t_ns) {
  if (semantic_ == nullptr) return;
  std::lock_guard<std::mutex> lock(semantic_mutex_);
  semantic_->AbsorbMap(std::move(objects), t_ns);
  const std::optional<Sim3d> enu_from_slam = semantic_->EnuFromSlam();
  std::lock_guard<std::mutex> geo_lock(geo_mutex_);
  enu_from_slam_ = enu_from_slam;
}

void System::AbsorbObjects(int serial, TimestampNs t_ns) {
  InactiveMap merged = TakeInactive(serial);  // its map is in the active one now
  {
    std::lock_guard<std::mutex> lock(atlas_mutex_);
    merged_into_[serial] = active_serial_;
  }
  JoinObjects(std::move(merged.objects), t_ns);
}

void System::ReactivateMap(int serial, TimestampNs t_ns) {
  InactiveMap back = TakeInactive(serial);  // its map and database are the tracker's now
  active_serial_ = serial;
  loop_closer_.Reset();
  JoinObjects(std::move(back.objects), t_ns);
}

int System::Resolve(int serial) const {
  for (auto it = merged_into_.find(serial); it != merged_into_.end();
       it = merged_into_.find(serial))
    serial = it->second;
  return serial;
}

int System::FinalMap() const {
  // Maps that are still there: the active one and those the atlas kept (a
  // discarded map may have tracked more frames).
  std::set<int> present{active_serial_};
  {
    std::lock_guard<std::mutex> lock(atlas_mutex_);
    for (const InactiveMap& m : inactive_) present.insert(m.serial);
  }
  std::map<int, int> tracked;  // serial -> frames tracked in it, after merges
  for (const FrameRecord& f : frames_) {
    const int serial = Resolve(f.map);
    if (f.state == TrackingState::kOk && present.count(serial) != 0) ++tracked[serial];
  }
  int best = active_serial_, best_count = tracked[active_serial_];
  for (const auto& [serial, count] : tracked) {
    if (count > best_count || (count == best_count && serial > best)) {
      best = serial;
      best_count = count;
    }
  }
  return best;
}

void System::ActivateFinalMap() {
  const int final_map = FinalMap();
  if (final_map == active_serial_) return;
  std::lock_guard<std::mutex> atlas_lock(atlas_mutex_);
  const auto it = FindInactive(final_map);
  auto lock = map_.Lock();
  std::unique_ptr<Map> active = map_.Detach();
  map_.Restore(std::move(*it->map));
  it->map = std::move(active);
  std::swap(it->database, database_);
  std::swap(it->serial, active_serial_);
  if (semantic_ != nullptr) {
    lock.unlock();
    std::lock_guard<std::mutex> semantic_lock(semantic_mutex_);
    SemanticMapper::MapObjects objects = semantic_->StartMap();
    const TimestampNs t_ns = frames_.empty() ? 0 : frames_.back().t_ns;
    semantic_->AbsorbMap(std::move(it->objects), t_ns);
    it->objects = std::move(objects);
  }
}

void System::AddGnss(const GnssFix& fix) {
  PTISIM_CHECK(!finished_);
  gnss_.Add(fix);
}

TrackResult System::Track(const cv::Mat& gray, TimestampNs t_ns) {
  PTISIM_CHECK(!finished_);
  const bool mapper_idle = options_.mode == PipelineMode::kLockstep ||
                           (!mapper_busy_ && mapping_queue_.Size() == 0);
  // Only a tracker starting a new map searches the kept ones.
  if (tracker_.state() == TrackingState::kNotInitialized)
    tracker_.SetOtherMaps(KeptMaps());
  TrackResult result = tracker_.Track(gray, t_ns, next_frame_index_++, mapper_idle);
  if (result.reactivated_map != 0) ReactivateMap(result.reactivated_map, t_ns);
  if (result.reset) {
    StartNewMap(/*keep=*/!result.collapsed);
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.resets;
  }
  // The pose is kept relative to its reference keyframe, taken before
  // mapping can move or cull that keyframe.
  FrameRecord record;
  record.frame_index = result.frame_index;
  record.t_ns = t_ns;
  record.state = result.state;
  record.relocalised = result.relocalised;
  record.map = active_serial_;
  record.inliers = result.inliers;
  record.cam_from_world_online = result.cam_from_world;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    record.loops_closed_before = stats_.loops_closed;
  }
  record.track_ms = result.track_ms;
  record.extract_ms = result.extract_ms;
  if (result.state == TrackingState::kOk) {
    auto lock = map_.Lock();
    record.reference_keyframe = tracker_.reference_keyframe();
    if (const std::optional<Rigid3d> ref = map_.KeyframePose(record.reference_keyframe)) {
      record.cam_from_reference = result.cam_from_world * ref->Inverse();
    } else {
      record.reference_keyframe = kNoId;
    }
  }
  {
    std::lock_guard<std::mutex> lock(geo_mutex_);
    if (enu_from_slam_ && result.state == TrackingState::kOk) {
      // Algorithm 1 lines 8 and 15: UP_Ec = <R, s x UP_Sc> + t.
      const Rigid3d world_from_cam = result.cam_from_world.Inverse();
      record.has_geo = true;
      record.enu_from_cam_online =
          Rigid3d(enu_from_slam_->rotation * world_from_cam.rotation,
                  enu_from_slam_->scale *
                          (enu_from_slam_->rotation * world_from_cam.translation) +
                      enu_from_slam_->translation);
    }
  }
  std::vector<SegmentationJob> semantic_jobs = SemanticJobsOf(result, gray);
  // The semantic stage reads keyframe poses: it starts after mapping and loop
  // closing settled them. Lockstep waits for that here, so every run reads
  // the same poses; realtime sends each job along with its keyframe, and the
  // last of the two threads pushes it on, so tracking never waits.
  const bool jobs_ride_along = options_.mode == PipelineMode::kRealtime;
  for (KeyframeId id : result.new_keyframes) {
    QueuedKeyframe keyframe{id, std::nullopt};
    for (SegmentationJob& job : semantic_jobs) {
      if (jobs_ride_along && job.id == id) keyframe.semantic_job = std::move(job);
    }
    {
      std::lock_guard<std::mutex> lock(idle_mutex_);
      ++in_flight_;
    }
    mapping_queue_.Push(std::move(keyframe));
  }
  if (options_.mode == PipelineMode::kLockstep) {
    WaitIdle();
    PushSemantic(semantic_jobs);
    WaitSemanticIdle();
  }

  frames_.push_back(record);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++stats_.frames;
  stats_.track_ms.push_back(result.track_ms);
  stats_.extract_ms.push_back(result.extract_ms);
  if (result.relocalised) ++stats_.relocalisations;
  return result;
}

void System::Finish() {
  if (finished_) return;
  finished_ = true;
  WaitIdle();
  WaitSemanticIdle();
  mapping_queue_.Close();
  loop_queue_.Close();
  segmentation_queue_.Close();
  semantic_queue_.Close();
  if (mapping_thread_.joinable()) mapping_thread_.join();
  if (loop_thread_.joinable()) loop_thread_.join();
  if (segmentation_thread_.joinable()) segmentation_thread_.join();
  if (semantic_thread_.joinable()) semantic_thread_.join();
  ActivateFinalMap();
  if (semantic_ != nullptr) semantic_->Refresh();
}

SemanticSnapshot System::Semantic() const {
  if (semantic_ == nullptr) return {};
  std::lock_guard<std::mutex> lock(semantic_mutex_);
  return semantic_->Snapshot();
}

std::vector<StampedPose> System::FrameTrajectory() const {
  auto lock = map_.Lock();
  std::vector<StampedPose> poses;
  for (const FrameRecord& f : frames_) {
    if (f.state != TrackingState::kOk || f.reference_keyframe == kNoId) continue;
    const std::optional<Rigid3d> ref = map_.KeyframePose(f.reference_keyframe);
    if (!ref) continue;
    poses.push_back({f.t_ns, (f.cam_from_reference * *ref).Inverse()});
  }
  return poses;
}

std::vector<StampedPose> System::OnlineTrajectory() const {
  std::vector<StampedPose> poses;
  for (const FrameRecord& f : frames_) {
    if (f.state == TrackingState::kOk)
      poses.push_back({f.t_ns, f.cam_from_world_online.Inverse()});
  }
  return poses;
}

std::vector<StampedPose> System::KeyframeTrajectory() const {
  auto lock = map_.Lock();
  std::vector<StampedPose> poses;
  for (const auto& [id, kf] : map_.keyframes()) {
    poses.push_back({kf.t_ns, kf.cam_from_world.Inverse()});
  }
  std::sort(poses.begin(), poses.end(),
            [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  return poses;
}

SystemStats System::Stats() const {
  SystemStats s;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    s = stats_;
  }
  bool initialised = false;
  for (const FrameRecord& f : frames_) {
    if (f.state == TrackingState::kOk) initialised = true;
    if (initialised && f.state != TrackingState::kOk) ++s.lost_frames;
  }
  s.final_map = active_serial_;
  std::map<int, int> tracked;  // serial -> frames tracked in it
  for (const FrameRecord& f : frames_)
    if (f.state == TrackingState::kOk) ++tracked[f.map];
  for (int serial = 1; serial < next_serial_; ++serial) {
    AtlasMapSummary m;
    m.serial = serial;
    m.tracked_frames = tracked[serial];
    const auto merged = merged_into_.find(serial);
    if (merged != merged_into_.end()) m.merged_into = merged->second;
    m.final = Resolve(serial) == active_serial_;
    s.maps.push_back(m);
  }
  auto lock = map_.Lock();
  s.keyframes = static_cast<int>(map_.KeyframeCount());
  s.points = static_cast<int>(map_.PointCount());
  return s;
}

void System::WriteMapPly(const std::string& path) const {
  auto lock = map_.Lock();
  std::string text = "ply\nformat ascii 1.0\nelement vertex " +
                     std::to_string(map_.PointCount()) +
                     "\nproperty float x\nproperty float y\nproperty float z\n"
                     "property uchar observations\nend_header\n";
  char line[128];
  for (const auto& [id, p] : map_.points()) {
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f %d\n", p.position.x(),
                  p.position.y(), p.position.z(),
                  static_cast<int>(std::min<size_t>(255, p.observations.size())));
    text += line;
  }
  WriteTextFile(path, text);
}

}  // namespace ptisim::slam
