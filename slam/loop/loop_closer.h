#pragma once
// Loop closing (Section 3.1, Figure 3; ORB-SLAM's LoopClosing): place
// recognition of each new keyframe against the keyframe database with a
// covisibility-consistency check, Sim(3) between the two ends (RANSAC, then
// refinement), fusion of the loop's map points, pose-graph optimisation of the
// essential graph over Sim(3) and a global bundle adjustment.
//
// The same place recognition searches the atlas's inactive maps (those
// tracking lost, ORB-SLAM3's Atlas): a place found there, consistent over
// `consistency` keyframes, merges that map into the active one. Its keyframes
// and points are moved in through the Sim(3) of the two ends, then welded
// as a loop is closed: fusion of the matched points across the seam, the
// essential graph with the new links, a global bundle adjustment.

#include <map>
#include <set>
#include <vector>

#include "slam/bow/keyframe_database.h"
#include "slam/bow/vocabulary.h"
#include "slam/core/camera.h"
#include "slam/frontend/orb_matcher.h"
#include "slam/map/map.h"
#include "slam/optim/bundle_adjustment.h"
#include "slam/optim/pose_graph.h"

namespace ptisim::slam {

class LoopCloser {
 public:
  struct Options {
    int min_keyframes_since_loop = 10;  // no detection in a map this young
    int consistency = 3;                // consecutive consistent detections required
    int min_bow_matches = 20;           // matches to attempt a Sim(3)
    int min_sim3_inliers = 20;          // inliers of the refined Sim(3)
    int min_loop_matches = 40;       // matches after projecting the loop's neighbourhood
    int essential_min_weight = 100;  // covisibility edges kept in the essential graph
    bool global_ba = true;           // full BA after each closure
    int global_ba_iterations = 10;
    PoseGraphOptions pose_graph;
    uint64_t seed = 1;
    bool Check() const;
  };

  struct Result {
    KeyframeId keyframe = kNoId;
    bool candidate = false;  // a consistent candidate was found
    bool closed = false;     // the loop was corrected
    KeyframeId loop_keyframe = kNoId;
    TimestampNs t_ns = 0;  // of `keyframe`
    int loop_matches = 0;
    double scale = 1.0;       // of the refined current_from_loop similarity
    bool scale_held = false;  // unobservable, kept at the RANSAC estimate
    int merged_map = 0;       // serial of the inactive map merged in (0: none)
    Sim3d active_from_merged;  // how its world was moved into the active one's
    double ms = 0.0;
  };

  LoopCloser(const Camera& camera, const Options& options, KeyframeDatabase* database,
             Map* map);

  // Detects and closes a loop at `keyframe`; failing that, detects a place
  // of one of `inactive` and merges that map in (Result::merged_map). Then
  // indexes the keyframe in the database.
  Result Process(KeyframeId keyframe, const std::vector<KeptMap>& inactive = {});

  int loops_closed() const { return loops_closed_; }
  void Reset();

 private:
  struct ConsistentGroup {
    std::set<KeyframeId> keyframes;
    int consistency = 0;
  };
  // Keyframes of `map` (the active one or an inactive one) that look like
  // `current`, consistent with `groups` (the candidates of the keyframes
  // before, updated here).
  std::vector<KeyframeId> DetectCandidates(KeyframeId current, const Map& map,
                                           const KeyframeDatabase& database,
                                           std::vector<ConsistentGroup>* groups) const;
  // The Sim(3) from a candidate of `loop_map` to `current`, with enough
  // matches; sets the loop state below.
  bool ComputeSim3(KeyframeId current, const std::vector<KeyframeId>& candidates,
                   const Map& loop_map, Result* result);
  // Detects a place of an inactive map and merges it in.
  bool DetectAndMerge(KeyframeId current, const std::vector<KeptMap>& inactive,
                      Result* result);
  // The loop's correction of the current keyframe's neighbourhood: its
  // keyframes' poses before and after, and which keyframe moved each point.
  struct LoopCorrection {
    std::map<KeyframeId, Sim3d> corrected, uncorrected;  // cam_from_world
    std::map<PointId, KeyframeId> corrected_by;
  };
  // CorrectLoop's steps: carry the current keyframe's correction to its
  // covisible keyframes and their points (ORB-SLAM's CorrectLoop); fuse the
  // loop's points into them, returning the new links (loop connections);
  // optimise the essential graph and move every point with its keyframe.
  void CorrectLoop(KeyframeId current);
  LoopCorrection CorrectNeighbourhood(KeyframeId current);
  std::map<KeyframeId, std::set<KeyframeId>> FuseLoopPoints(KeyframeId current,
                                                            const LoopCorrection& c);
  void OptimizeEssentialGraph(
      const LoopCorrection& c,
      const std::map<KeyframeId, std::set<KeyframeId>>& loop_connections);
  void GlobalBundleAdjustment();

  Camera camera_;
  Options options_;
  OrbMatcher matcher_;
  KeyframeDatabase* database_;
  Map* map_;
  std::vector<ConsistentGroup> consistent_groups_;
  std::map<int, std::vector<ConsistentGroup>> merge_groups_;  // per inactive map
  KeyframeId last_loop_keyframe_ = kNoId;
  int loops_closed_ = 0;
  // State of the loop being closed, between ComputeSim3 and CorrectLoop.
  KeyframeId loop_keyframe_ = kNoId;
  Sim3d current_from_world_;           // corrected pose of the current keyframe
  std::vector<PointId> loop_matches_;  // per keypoint of current: loop point or kNoId
  std::vector<PointId> loop_points_;   // points of the loop keyframe's neighbourhood
};

}  // namespace ptisim::slam
