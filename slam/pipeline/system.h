#pragma once
// slam::System (Figure 3): tracking in the caller's thread; local mapping and
// loop closing in their own threads, joined by bounded queues of keyframe
// ids; with a segmenter, a segmentation thread and a semantic-positioning
// thread (Section 3.2) fed with every new keyframe. In lockstep mode Track()
// returns only once every thread has finished the keyframes it created (the
// semantic ones after mapping and loop closing), so a run is deterministic; in
// realtime mode the threads run free, the tracker skips keyframes while
// mapping is busy and never waits for the semantic threads (loose coupling:
// keyframes they cannot take are dropped and counted).
//
// The atlas (ORB-SLAM3's): when tracking starts a new map (lost while the
// map is young, or lost for Tracker::Options::new_map_after_lost_s), the old
// map is kept inactive with its keyframe
// database and its semantic objects, and the loop-closing thread merges it
// back when it recognises one of its places (LoopCloser); until the new map
// is initialised, relocalisation searches the inactive maps too, and goes on
// in the one it finds (Tracker::SetOtherMaps). The outputs come
// from the final map: the one with the most tracked frames, after merges.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/bow/keyframe_database.h"
#include "slam/bow/vocabulary.h"
#include "slam/core/bounded_queue.h"
#include "slam/core/camera.h"
#include "slam/core/gnss.h"
#include "slam/core/sequence.h"
#include "slam/frontend/tracker.h"
#include "slam/geo/gnss_prior.h"
#include "slam/loop/loop_closer.h"
#include "slam/map/map.h"
#include "slam/mapping/local_mapper.h"
#include "slam/pipeline/semantic_mapper.h"
#include "slam/semantic/segmenter.h"

namespace ptisim::slam {

enum class PipelineMode { kLockstep, kRealtime };
std::vector<std::string> PipelineModeNames();             // "lockstep", "realtime"
PipelineMode ParsePipelineMode(const std::string& name);  // one of PipelineModeNames()
const char* PipelineModeName(PipelineMode mode);

struct SystemOptions {
  PipelineMode mode = PipelineMode::kLockstep;
  Tracker::Options tracker;
  LocalMapper::Options mapper;
  LoopCloser::Options loop;
  SemanticOptions semantic;
  bool loop_closing = true;  // run the loop-closing thread
  bool atlas = true;         // keep the maps tracking lost, to merge (false: discard)
  // A lost map with fewer keyframes is discarded all the same, as ORB-SLAM3
  // discards one (Tracking: KeyFramesInMap() < 10 resets the active map):
  // merged back, a map that small brought its poor early poses in (a
  // campaign run: ATE 0.33 -> 9.97 cm from the 81 frames of a map lost at
  // 5.85 s).
  int atlas_min_keyframes = 10;
  int queue_capacity = 16;   // keyframes waiting between threads
  bool Check() const;
};

// Per-frame record kept for the outputs.
struct FrameRecord {
  uint64_t frame_index = 0;
  TimestampNs t_ns = 0;
  TrackingState state = TrackingState::kNotInitialized;
  bool relocalised = false;
  int map = 0;                            // serial of the atlas map tracked in
  KeyframeId reference_keyframe = kNoId;  // pose kept relative to it
  Rigid3d cam_from_reference;
  Rigid3d cam_from_world_online;  // the pose as tracked, before later corrections
  int loops_closed_before = 0;    // loop closures completed when it was tracked
  int inliers = 0;
  double track_ms = 0.0, extract_ms = 0.0;
  // Algorithm 1 lines 8/15: the pose in ENU through the transform in use when
  // the frame was tracked (has_geo false before geo-positioning started).
  bool has_geo = false;
  Rigid3d enu_from_cam_online;
};

// One map of the atlas, at the end of the run.
struct AtlasMapSummary {
  int serial = 0;          // 1, 2, ... in creation order
  int tracked_frames = 0;  // frames tracked in it
  int merged_into = 0;     // serial of the map it was merged into (0: none)
  bool final = false;      // in the final map (it is, or was merged into it)
};

struct SystemStats {
  int frames = 0;
  int lost_frames = 0;  // frames after initialisation not tracked
  int relocalisations = 0;
  int resets = 0;
  int loops_closed = 0;
  int merges = 0;                              // inactive maps merged into the active one
  std::vector<LoopCloser::Result> map_merges;  // in order
  std::vector<AtlasMapSummary> maps;
  int final_map = 0;           // serial of the map the outputs come from
  int scale_anchored_bas = 0;  // local BAs that held the map's scale (LocalMapper)
  std::vector<LoopCloser::Result> loop_closures;  // the closed ones, in order
  int keyframes = 0;                              // in the map at the end
  int points = 0;
  int semantic_dropped = 0;  // keyframes the semantic threads could not take (realtime)
  std::vector<double> track_ms, extract_ms, mapping_ms, local_ba_ms, loop_ms;
};

class System {
 public:
  // Without `segmenter` (or with semantic.enabled false) the semantic threads
  // do not run; `survey` (the surveyed object positions) enables Algorithm 1.
  System(const Camera& camera, const SystemOptions& options,
         std::shared_ptr<const Vocabulary> vocabulary,
         std::shared_ptr<Segmenter> segmenter = nullptr,
         std::optional<Survey> survey = std::nullopt);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // Tracks one 8-bit grey image (caller's thread).
  TrackResult Track(const cv::Mat& gray, TimestampNs t_ns);
  // A GNSS fix of the drone's receiver, given before the frames after it
  // (caller's thread; times increasing). With a survey the semantic thread
  // may use the fixes to choose between association hypotheses
  // (slam/geo/gnss_prior.h), never as a position.
  void AddGnss(const GnssFix& fix);
  // Waits until every thread is idle, then stops them. Further Track calls
  // are not allowed.
  void Finish();

  // world_from_cam of every tracked frame, through its reference keyframe's
  // final pose (frames before initialisation or lost are left out).
  std::vector<StampedPose> FrameTrajectory() const;
  std::vector<StampedPose> KeyframeTrajectory() const;
  // The poses as tracked, before local BA or loop closure moved them (drift).
  std::vector<StampedPose> OnlineTrajectory() const;
  const std::vector<FrameRecord>& frames() const { return frames_; }
  SystemStats Stats() const;
  // Map points as PLY (ASCII), world coordinates of the SLAM frame.
  void WriteMapPly(const std::string& path) const;
  const Map& map() const { return map_; }
  const Camera& camera() const { return camera_; }
  bool semantic_enabled() const { return semantic_ != nullptr; }
  // Objects, batches and geo state, re-expressed through the final poses
  // (empty without the semantic threads). After Finish().
  SemanticSnapshot Semantic() const;

 private:
  struct SegmentationJob {
    KeyframeId id = kNoId;
    SegmentationInput input;
  };
  // A keyframe on its way through mapping and loop closing. Realtime: its
  // semantic job rides along, and the last of the two threads pushes it (the
  // semantic stage reads poses they settled); lockstep pushes it after them.
  struct QueuedKeyframe {
    KeyframeId id = kNoId;
    std::optional<SegmentationJob> semantic_job;
  };
  // The segmentation jobs of a frame's new keyframes, each with its own image
  // (kept for the last kRecentFrames frames); none without the semantic threads.
  std::vector<SegmentationJob> SemanticJobsOf(const TrackResult& result,
                                              const cv::Mat& gray);
  void MappingLoop();
  void LoopClosingLoop();
  void SegmentationLoop();
  void SemanticLoop();
  void WaitIdle();          // mapping and loop closing
  void WaitSemanticIdle();  // segmentation and semantic positioning
  void PushSemantic(const std::vector<SegmentationJob>& jobs);
  // A keyframe is through mapping and loop closing: its semantic job (if it
  // rides along) goes on, and the pipeline has one keyframe less in flight.
  void FinishKeyframe(QueuedKeyframe keyframe);
  // Tracking starts a new map: the atlas keeps the old one, unless `keep` is
  // false (a collapsed map: its geometry is degenerate, any point fits on its
  // ray, so neither merging nor relocalising into it can be trusted).
  void StartNewMap(bool keep);
  // The map with the most tracked frames becomes the active one (Finish).
  void ActivateFinalMap();
  // The kept maps as relocalisation and place recognition search them.
  std::vector<KeptMap> KeptMaps();
  // Inactive map `serial` (the caller holds atlas_mutex_); it must be there.
  struct InactiveMap;
  std::list<InactiveMap>::iterator FindInactive(int serial);
  // Removes inactive map `serial` from the atlas and returns it.
  InactiveMap TakeInactive(int serial);
  // Objects of another map join the active one's, associated again with
  // the fixes until `t_ns`; tracking's geo transform follows.
  void JoinObjects(SemanticMapper::MapObjects objects, TimestampNs t_ns);
  // After the loop closer merged map `serial` in: its objects join (at the
  // merging keyframe's time `t_ns`).
  void AbsorbObjects(int serial, TimestampNs t_ns);
  // Relocalisation went back into inactive map `serial` (Tracker::
  // SetOtherMaps) at `t_ns`: it is the active one again, its objects too.
  void ReactivateMap(int serial, TimestampNs t_ns);
  int FinalMap() const;
  int Resolve(int serial) const;  // the map `serial` lives on in after merges

  Camera camera_;
  SystemOptions options_;
  std::shared_ptr<const Vocabulary> vocabulary_;
  Map map_;
  KeyframeDatabase database_;
  Tracker tracker_;
  LocalMapper mapper_;
  LoopCloser loop_closer_;

  BoundedQueue<QueuedKeyframe> mapping_queue_;
  BoundedQueue<QueuedKeyframe> loop_queue_;
  std::mutex idle_mutex_;
  std::condition_variable idle_cv_;
  int in_flight_ = 0;  // keyframes pushed and not yet through both threads
  std::atomic<bool> mapper_busy_{false};
  std::thread mapping_thread_, loop_thread_;

  GnssLog gnss_;  // the receiver's fixes so far, read by the semantic thread
  std::shared_ptr<Segmenter> segmenter_;
  std::unique_ptr<SemanticMapper> semantic_;  // guarded by semantic_mutex_
  mutable std::mutex semantic_mutex_;
  BoundedQueue<SegmentationJob> segmentation_queue_;
  BoundedQueue<SemanticKeyframe> semantic_queue_;
  int semantic_in_flight_ = 0;  // guarded by idle_mutex_
  std::thread segmentation_thread_, semantic_thread_;

  // The atlas: maps tracking lost, with their database and objects.
  struct InactiveMap {
    int serial = 0;
    std::unique_ptr<Map> map;
    KeyframeDatabase database;
    SemanticMapper::MapObjects objects;
  };
  mutable std::mutex atlas_mutex_;
  std::list<InactiveMap> inactive_;  // guarded by atlas_mutex_; addresses stay
  std::map<int, int> merged_into_;   // serial -> the serial it merged into
  int active_serial_ = 1;
  int next_serial_ = 2;
  // The last frames' images, for keyframes made of an earlier frame.
  static constexpr size_t kRecentFrames = 128;
  std::deque<std::pair<uint64_t, cv::Mat>> recent_gray_;
  mutable std::mutex geo_mutex_;
  std::optional<Sim3d> enu_from_slam_;  // Algorithm 1's transform, for tracking
  bool finished_ = false;
  uint64_t next_frame_index_ = 0;

  std::vector<FrameRecord> frames_;
  mutable std::mutex stats_mutex_;
  SystemStats stats_;
};

}  // namespace ptisim::slam
