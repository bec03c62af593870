#pragma once
// Local mapping (Section 3.1, Figure 3; ORB-SLAM's LocalMapping): for each new
// keyframe, bind its matched points, cull weak recent points, triangulate new
// points with covisible neighbours, fuse duplicates, run local bundle
// adjustment (Ceres) and cull redundant keyframes (the 90 % rule).

#include <cstdint>
#include <list>
#include <vector>

#include "slam/bow/keyframe_database.h"
#include "slam/core/camera.h"
#include "slam/frontend/orb_matcher.h"
#include "slam/map/map.h"
#include "slam/optim/bundle_adjustment.h"

namespace ptisim::slam {

class LocalMapper {
 public:
  struct Options {
    int triangulation_neighbours = 20;  // covisible keyframes to triangulate with (mono)
    int fusion_neighbours = 20;         // first-ring neighbours to fuse with
    double min_baseline_ratio = 0.01;   // baseline / median depth to triangulate
    double redundancy_ratio = 0.9;  // keyframe culled when this share of its points...
    int redundancy_observers = 3;   // ...is seen by this many other keyframes
    // Keyframes younger than this many keyframes are never culled. ORB-SLAM
    // has no such rule, but it rarely inserts a keyframe per few frames as
    // lockstep mode does; culling each one at once starved the map (measured
    // on the default orbit: inliers fell from ~250 to ~50 in 25 s).
    int cull_min_age = 8;
    BundleAdjustmentOptions ba;  // local BA (single-threaded Ceres)
    // Hold the map's scale in a local BA whose window is the whole map (see
    // LocalBundleAdjustment), once that window has this many keyframes; 0: off.
    // 1 anchors young maps too, which was measured worse under rapid rotation
    // (README, "The scale anchor").
    int scale_anchor_min_keyframes = 30;
    bool Check() const;
  };

  // Per-keyframe statistics.
  struct Result {
    KeyframeId keyframe = kNoId;
    int new_points = 0;        // triangulated
    int culled_points = 0;     // recent points removed
    int fused_points = 0;      // duplicates merged
    int culled_keyframes = 0;  // redundant keyframes removed
    bool ran_ba = false;
    bool scale_anchored = false;  // the BA held the map's scale
    double ba_ms = 0.0;
    double total_ms = 0.0;
  };

  // `database` may be null; when given, culled keyframes are removed from it.
  LocalMapper(const Camera& camera, const Options& options, Map* map,
              KeyframeDatabase* database);

  // Does all the work for one keyframe. `more_queued` skips fusion and BA,
  // as ORB-SLAM does when keyframes pile up.
  Result Process(KeyframeId keyframe, bool more_queued);

  // Forgets recent points (after a map reset).
  void Reset() { recent_points_.clear(); }

 private:
  void BindKeyframe(KeyframeId id);
  int CullRecentPoints(KeyframeId current);
  int TriangulateNewPoints(KeyframeId current);
  int FuseWithNeighbours(KeyframeId current);
  // True when it ran and its result was kept; `scale_anchored` tells whether
  // it held the map's scale.
  bool LocalBundleAdjustment(KeyframeId current, bool* scale_anchored);
  // The local window's BA problem as copied out of the map.
  struct LocalProblem {
    BaProblem problem;
    std::vector<KeyframeId> camera_ids;  // per problem camera
    std::vector<PointId> point_ids;      // per problem point
    uint64_t generation = 0;             // the map's when copied
  };
  // Under the map's lock: `current`, its covisible keyframes and their
  // points, with the keyframes that also see those points held fixed; false
  // when `current` is gone.
  bool CopyLocalProblem(KeyframeId current, LocalProblem* local) const;
  // Fixes one keyframe if none is, and sets the scale anchor (see the .cc).
  void AnchorScale(LocalProblem* local) const;
  // Under the map's lock: the solved poses and points, outliers unobserved.
  void WriteBack(const LocalProblem& local, const BaSummary& summary);
  int CullRedundantKeyframes(KeyframeId current);

  Camera camera_;
  Options options_;
  OrbMatcher matcher_;
  Map* map_;
  KeyframeDatabase* database_;
  std::list<PointId> recent_points_;
};

}  // namespace ptisim::slam
