#pragma once
// Tracking (Section 3.1, Figure 3; ORB-SLAM's Tracking without its 1,600-line
// body): per frame, ORB extraction, then monocular initialisation or pose
// tracking (constant-velocity model, reference-keyframe fallback, local map),
// relocalisation when lost, and the keyframe decision. Runs in the caller's
// thread; new keyframes are inserted into the map and named in the result for
// the local-mapping thread.

#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/bow/keyframe_database.h"
#include "slam/bow/vocabulary.h"
#include "slam/core/camera.h"
#include "slam/core/time.h"
#include "slam/frontend/frame.h"
#include "slam/frontend/orb_extractor.h"
#include "slam/frontend/orb_matcher.h"
#include "slam/geometry/two_view_geometry.h"
#include "slam/map/map.h"
#include "slam/optim/pose_optimizer.h"

namespace ptisim::slam {

enum class TrackingState { kNotInitialized, kOk, kLost };
const char* TrackingStateName(TrackingState state);

// What tracking made of one frame.
struct TrackResult {
  uint64_t frame_index = 0;
  TimestampNs t_ns = 0;
  TrackingState state = TrackingState::kNotInitialized;
  bool relocalised = false;  // recovered from kLost on this frame
  // The constant-velocity model found the pose (before the local map); false
  // when the reference keyframe or relocalisation did, or nothing ran.
  bool by_motion_model = false;
  bool initialised = false;  // the map was created on this frame
  int reactivated_map = 0;   // the atlas map relocalisation went back into (0: none)
  bool reset = false;  // a new map starts (lost while young, collapsed, or lost long)
  bool collapsed = false;  // that map collapsed (its geometry is degenerate)
  std::vector<KeyframeId> new_keyframes;  // for local mapping, oldest first
  Rigid3d cam_from_world;                 // valid when state == kOk
  int inliers = 0;                        // matched map points after pose optimisation
  double extract_ms = 0.0;                // ORB extraction
  double track_ms = 0.0;                  // whole Track() call
};

class Tracker {
 public:
  struct Options {
    OrbExtractor::Options orb;  // Section 4.1: 1500 features, 8 levels, 1.2
    // Monocular initialisation. Its parallax bar is 2 degrees, not ORB-SLAM's
    // 1: on the orbit's slow start, a map made at 1 degree had depths poor
    // enough to shrink the estimated motion until triangulation stopped
    // (measured: scale drift 3.4 -> 39 within 1.5 s; 2 degrees: none).
    // Its RANSAC seed is 1, as the loop closer's and the YAML's `seed`, so
    // SystemOptions() draws what `ptisim run` draws.
    TwoViewOptions two_view = [] {
      TwoViewOptions o;
      o.min_parallax_deg = 2.0;
      o.seed = 1;
      return o;
    }();
    PoseOptimizerOptions pose;           // motion-only BA
    int min_init_matches = 100;          // matches to attempt initialisation
    // Search windows in pixels at the reference focal length, scaled up with
    // the camera's (SearchRadiusScale in slam/core/camera.h).
    double init_window_px = 100.0;       // search window for initial matches
    int min_init_points = 100;           // points the initial map must have
    double projection_radius_px = 15.0;  // motion-model search radius at level 0
    int min_inliers = 30;                // local-map inliers to stay tracking
    int min_inliers_after_reloc = 50;    // the same just after relocalisation
    int keyframe_max_frames = 20;        // a keyframe at least this often (camera fps)
    int keyframe_min_frames = 0;         // and at most this often
    double keyframe_ratio = 0.9;  // new keyframe when tracked < ratio * reference's
    // Lost with a map of at most this many keyframes: start over. ORB-SLAM2
    // uses 5; ours is larger because a weak first map (a near-rotation
    // two-view solution, few points) degrades for seconds before tracking
    // fails, and relocalising into it gains nothing: on the default orbit,
    // seeds 13, 15 and 20 got lost with 31, 22 and 12 keyframes and stayed
    // lost for 42-52 s; reset at 40 each re-initialised within 9-159 frames
    // and tracked on at 0.4-0.6 cm ATE (the first 600 frames).
    int reset_below_keyframes = 60;
    // A map that small whose tracked frame sees its points at a median depth
    // below this share of the initial one (1 after the initial scaling) is
    // shrinking into the zero-baseline solution, where all cameras meet and
    // any point fits on its ray: start over too (0, or reset_below_keyframes
    // 0: never). Seed 4's first map's path per true metre shrank 38-fold
    // within 2.75 s, seed 18's second 130-fold in 1.3 s, while the flight
    // kept its distance to the tower. A camera that truly closes in to a
    // tenth of its starting distance within the map's first
    // reset_below_keyframes keyframes is reset too: set 0 for such sequences.
    double collapse_depth_ratio = 0.1;
    // Lost with a larger map for this long: start a new map too (the owner
    // keeps the lost one in the atlas, to merge it back when a place of it is
    // recognised). ORB-SLAM3 waits 5 s (time_recently_lost); ours starts
    // sooner because a new map takes about 2 s to initialise, the atlas
    // keeps the old one, and relocalisation into the old map from a new
    // map's keyframes happens through the merge. 0: never, relocalise only.
    double new_map_after_lost_s = 1.0;
    // Until a new map is initialised, relocalisation also searches the
    // atlas's other maps (SetOtherMaps) and goes on in the one it finds.
    bool relocalise_in_other_maps = true;
    bool Check() const;
  };

  // `vocabulary`, `database` and `map` outlive the tracker; the database is
  // guarded by the map's mutex.
  Tracker(const Camera& camera, const Options& options, const Vocabulary* vocabulary,
          KeyframeDatabase* database, Map* map);

  // Tracks one 8-bit grey image. `mapper_idle` tells whether local mapping
  // would take a keyframe now (always true in lockstep mode).
  TrackResult Track(const cv::Mat& gray, TimestampNs t_ns, uint64_t frame_index,
                    bool mapper_idle);

  // Forgets the map state (after a reset of the map by the owner).
  void Reset();

  // The atlas's other maps, which relocalisation also searches while a new
  // map is not initialised yet. When a frame relocalises in one, its
  // contents and database move into the tracker's own (empty) map and
  // database, and TrackResult::reactivated_map names it; the owner keeps
  // the rest of its state. Guarded like the map.
  void SetOtherMaps(std::vector<KeptMap> maps) { other_maps_ = std::move(maps); }
  TrackingState state() const { return state_; }
  // Keyframe the last tracked frame is anchored to.
  KeyframeId reference_keyframe() const { return reference_keyframe_; }

 private:
  void Initialize(TrackResult* result);
  bool CreateInitialMap(const TwoViewResult& two_view, const std::vector<int>& matches,
                        TrackResult* result);
  bool TrackWithMotionModel();
  bool TrackReferenceKeyframe();
  bool TrackLocalMap();
  bool Relocalize();
  bool RelocalizeInOtherMap(TrackResult* result);
  void UpdateLocalMap();
  int OptimizeCurrentPose();          // returns inliers; drops outlier matches
  double MedianTrackedDepth() const;  // of the current frame's matched points; 0: none
  bool NeedNewKeyframe(bool mapper_idle) const;
  KeyframeId CreateKeyframe();
  // A keyframe of `frame` at `cam_from_world`, with its bag of words; no
  // points (the callers set them) and not yet in the map.
  Keyframe KeyframeOf(const Frame& frame, const Rigid3d& cam_from_world) const;
  void ComputeBow(Features* features) const;

  Camera camera_;
  Options options_;
  OrbExtractor extractor_;
  OrbMatcher matcher_;
  const Vocabulary* vocabulary_;
  KeyframeDatabase* database_;
  Map* map_;

  TrackingState state_ = TrackingState::kNotInitialized;
  Frame current_;
  Frame last_;
  std::optional<Frame> init_frame_;
  std::vector<Eigen::Vector2d> init_predicted_;
  std::optional<Rigid3d> velocity_;
  KeyframeId last_reference_ = kNoId;  // last frame's pose is kept relative to it,
  Rigid3d last_from_reference_;        // so BA and loop corrections carry over  //
                                       // cur_from_last of the last two tracked frames
  KeyframeId reference_keyframe_ = kNoId;
  uint64_t last_keyframe_frame_ = 0;
  uint64_t last_relocalisation_frame_ = 0;
  TimestampNs lost_since_ns_ = 0;  // first frame not tracked since the last tracked one
  bool relocalised_recently_ = false;
  std::vector<KeyframeId> local_keyframes_;
  std::vector<PointId> local_points_;
  std::vector<KeptMap> other_maps_;
};

}  // namespace ptisim::slam
