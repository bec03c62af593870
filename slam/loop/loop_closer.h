#pragma once
// Loop closing (Section 3.1, Figure 3; ORB-SLAM's LoopClosing): place
// recognition of each new keyframe against the keyframe database with a
// covisibility-consistency check, Sim(3) between the two ends (RANSAC, then
// refinement), fusion of the loop's map points, pose-graph optimisation of the
// essential graph over Sim(3) and a global bundle adjustment.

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
    double ms = 0.0;
  };

  LoopCloser(const Camera& camera, const Options& options, KeyframeDatabase* database,
             Map* map);

  // Detects and closes a loop at `keyframe`, then indexes it in the database.
  Result Process(KeyframeId keyframe);

  int loops_closed() const { return loops_closed_; }
  void Reset();

 private:
  struct ConsistentGroup {
    std::set<KeyframeId> keyframes;
    int consistency = 0;
  };
  std::vector<KeyframeId> DetectCandidates(KeyframeId current);
  bool ComputeSim3(KeyframeId current, const std::vector<KeyframeId>& candidates,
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
  KeyframeId last_loop_keyframe_ = kNoId;
  int loops_closed_ = 0;
  // State of the loop being closed, between ComputeSim3 and CorrectLoop.
  KeyframeId loop_keyframe_ = kNoId;
  Sim3d current_from_world_;           // corrected pose of the current keyframe
  std::vector<PointId> loop_matches_;  // per keypoint of current: loop point or kNoId
  std::vector<PointId> loop_points_;   // points of the loop keyframe's neighbourhood
};

}  // namespace ptisim::slam
