#pragma once
// slam::System (Figure 3): tracking in the caller's thread; local mapping and
// loop closing in their own threads, joined by bounded queues of keyframe
// ids. In lockstep mode Track() returns only once both threads have finished
// the keyframes it created, so a run is deterministic; in realtime mode the
// threads run free and the tracker skips keyframes while mapping is busy.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/bow/keyframe_database.h"
#include "slam/bow/vocabulary.h"
#include "slam/core/bounded_queue.h"
#include "slam/core/camera.h"
#include "slam/core/sequence.h"
#include "slam/frontend/tracker.h"
#include "slam/loop/loop_closer.h"
#include "slam/map/map.h"
#include "slam/mapping/local_mapper.h"

namespace ptisim::slam {

enum class PipelineMode { kLockstep, kRealtime };
PipelineMode ParsePipelineMode(const std::string& name);  // "lockstep" | "realtime"
const char* PipelineModeName(PipelineMode mode);

struct SystemOptions {
  PipelineMode mode = PipelineMode::kLockstep;
  Tracker::Options tracker;
  LocalMapper::Options mapper;
  LoopCloser::Options loop;
  bool loop_closing = true;  // run the loop-closing thread
  int queue_capacity = 16;   // keyframes waiting between threads
  bool Check() const;
};

// Per-frame record kept for the outputs.
struct FrameRecord {
  uint64_t frame_index = 0;
  TimestampNs t_ns = 0;
  TrackingState state = TrackingState::kNotInitialized;
  bool relocalised = false;
  KeyframeId reference_keyframe = kNoId;  // pose kept relative to it
  Rigid3d cam_from_reference;
  Rigid3d cam_from_world_online;  // the pose as tracked, before later corrections
  int loops_closed_before = 0;    // loop closures completed when it was tracked
  int inliers = 0;
  double track_ms = 0.0, extract_ms = 0.0;
};

struct SystemStats {
  int frames = 0;
  int lost_frames = 0;  // frames after initialisation not tracked
  int relocalisations = 0;
  int resets = 0;
  int loops_closed = 0;
  int keyframes = 0;  // in the map at the end
  int points = 0;
  std::vector<double> track_ms, extract_ms, mapping_ms, local_ba_ms, loop_ms;
};

class System {
 public:
  System(const Camera& camera, const SystemOptions& options,
         std::shared_ptr<const Vocabulary> vocabulary);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // Tracks one 8-bit grey image (caller's thread).
  TrackResult Track(const cv::Mat& gray, TimestampNs t_ns);
  // Waits until both threads are idle, then stops them. Further Track calls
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

 private:
  void MappingLoop();
  void LoopClosingLoop();
  void WaitIdle();
  void ResetMap();

  Camera camera_;
  SystemOptions options_;
  std::shared_ptr<const Vocabulary> vocabulary_;
  Map map_;
  KeyframeDatabase database_;
  Tracker tracker_;
  LocalMapper mapper_;
  LoopCloser loop_closer_;

  BoundedQueue<KeyframeId> mapping_queue_;
  BoundedQueue<KeyframeId> loop_queue_;
  std::mutex idle_mutex_;
  std::condition_variable idle_cv_;
  int in_flight_ = 0;  // keyframes pushed and not yet through both threads
  std::atomic<bool> mapper_busy_{false};
  std::thread mapping_thread_, loop_thread_;
  bool finished_ = false;
  uint64_t next_frame_index_ = 0;

  std::vector<FrameRecord> frames_;
  mutable std::mutex stats_mutex_;
  SystemStats stats_;
};

}  // namespace ptisim::slam
