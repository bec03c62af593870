#pragma once
// The SLAM map: keyframes, map points, their observations, the covisibility
// graph and the spanning tree (Section 3.1; ORB-SLAM's map, with ids instead
// of raw pointers). Entities live in ordered containers keyed by id, so every
// traversal is deterministic, and a removed entity is simply not found.
//
// Threading: one mutex guards the whole map. Whoever reads or writes it holds
// `Lock()`; long computations (bundle adjustment) copy what they need out,
// work unlocked and write back under the lock.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/core/time.h"
#include "slam/core/transform.h"
#include "slam/map/features.h"

namespace ptisim::slam {

class KeyframeDatabase;

using KeyframeId = uint64_t;
using PointId = uint64_t;
constexpr uint64_t kNoId = 0;  // ids start at 1

// Scale of each pyramid level and the measurement variance it implies.
struct ScalePyramid {
  int levels = 8;
  double factor = 1.2;
  std::vector<double> scale;       // factor^level
  std::vector<double> sigma2;      // scale^2: variance of a keypoint position, px^2
  std::vector<double> inv_sigma2;  // 1 / sigma2
  static ScalePyramid Make(int levels, double factor);
};

struct Keyframe {
  KeyframeId id = kNoId;
  uint64_t frame_index = 0;  // index of the frame it was made from
  TimestampNs t_ns = 0;
  Rigid3d cam_from_world;
  Features features;
  std::vector<PointId> points;  // per keypoint; kNoId when unmatched

  // Covisibility graph: keyframe -> number of shared map points (>= 15, or the
  // single best when none reaches it), and the same sorted by weight.
  std::map<KeyframeId, int> covisibility;
  std::vector<std::pair<int, KeyframeId>> ordered_covisible;  // weight desc, id asc
  KeyframeId parent = kNoId;                                  // spanning tree
  std::set<KeyframeId> children;
  std::set<KeyframeId> loop_edges;
  bool fixed = false;  // the first keyframe anchors the gauge

  Eigen::Vector3d Center() const { return cam_from_world.Inverse().translation; }
  // Up to `n` most covisible keyframes (all when n < 0).
  std::vector<KeyframeId> BestCovisible(int n) const;
  // Covisible keyframes sharing at least `min_weight` points.
  std::vector<KeyframeId> CovisibleWithWeight(int min_weight) const;
  // Number of keypoints with a map point observed by at least `min_observations`
  // keyframes.
  int TrackedPoints(const class Map& map, int min_observations) const;
  // Median depth of its map points (camera z), or -1 when it has none.
  double MedianDepth(const class Map& map) const;
};

struct MapPoint {
  PointId id = kNoId;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    // mean viewing direction (unit)
  cv::Mat descriptor;                      // the most representative of its views
  std::map<KeyframeId, int> observations;  // keyframe -> keypoint index
  KeyframeId reference_keyframe = kNoId;
  KeyframeId first_keyframe = kNoId;
  double min_distance = 0.0, max_distance = 0.0;  // scale-invariance range, map units
  int visible = 1;                                // frames in whose frustum it was
  int found = 1;                                  // frames that matched it

  double FoundRatio() const { return static_cast<double>(found) / visible; }
  // Pyramid level at which a point at `distance` is expected to be detected.
  int PredictLevel(double distance, const ScalePyramid& pyramid) const;
};

class Map {
 public:
  explicit Map(const ScalePyramid& pyramid) : pyramid_(pyramid) {}

  std::unique_lock<std::mutex> Lock() const {
    return std::unique_lock<std::mutex>(mutex_);
  }
  const ScalePyramid& pyramid() const { return pyramid_; }

  // Adds a keyframe (its id is assigned here) and returns it.
  Keyframe& AddKeyframe(Keyframe keyframe);
  // Adds a point first seen by `reference`; returns it (no observations yet).
  MapPoint& AddPoint(const Eigen::Vector3d& position, KeyframeId reference);

  Keyframe* keyframe(KeyframeId id);
  const Keyframe* keyframe(KeyframeId id) const;
  MapPoint* point(PointId id);
  const MapPoint* point(PointId id) const;
  const std::map<KeyframeId, Keyframe>& keyframes() const { return keyframes_; }
  const std::map<PointId, MapPoint>& points() const { return points_; }
  size_t KeyframeCount() const { return keyframes_.size(); }
  size_t PointCount() const { return points_.size(); }

  // Links keypoint `index` of `keyframe` to `point` both ways.
  void AddObservation(PointId point, KeyframeId keyframe, int index);
  // Unlinks them; a point left with fewer than two views is removed.
  void EraseObservation(PointId point, KeyframeId keyframe);
  // Removes a point and all its links.
  void ErasePoint(PointId point);
  // Merges `old_point` into `keep` (observations, counters); removes `old_point`.
  void ReplacePoint(PointId old_point, PointId keep);
  // Removes a keyframe: its observations, graph edges; children re-parented
  // to their most covisible keyframe already in the tree (ORB-SLAM's SetBadFlag).
  void EraseKeyframe(KeyframeId keyframe);

  // Recomputes the covisibility edges of `keyframe` (and the reciprocal ones);
  // the first call also sets its spanning-tree parent.
  void UpdateConnections(KeyframeId keyframe);
  // Recomputes a point's normal, distance range and representative descriptor.
  void UpdatePointStatistics(PointId point);

  // Pose of a keyframe, also after it was removed: a removed keyframe keeps
  // its pose relative to its parent (ORB-SLAM's trajectory through culled
  // keyframes). nullopt for an unknown id.
  std::optional<Rigid3d> KeyframePose(KeyframeId id) const;
  // Removes everything (a tracking reset); ids keep counting.
  void Clear();
  // The atlas: moves everything into a new map, which takes no more ids,
  // leaving this one empty (ids keep counting here, so the ids of one atlas
  // never collide). The generation counts on.
  std::unique_ptr<Map> Detach();
  // Moves everything of a detached map back in, as it is (this one must
  // hold no keyframe): tracking goes on in it.
  void Restore(Map&& other);
  // A merge: moves everything of `other` in, re-expressed through the
  // similarity `this_from_other` of their world frames. Its keyframes lose
  // their gauge flag (this map's anchors the merged one). Ids must not
  // collide (those of maps detached from this one do not).
  void Absorb(Map&& other, const Sim3d& this_from_other);

  // Counts a change that moves poses wholesale (loop closure), so that work
  // computed on an older state (a bundle adjustment) can tell and be dropped.
  uint64_t generation() const { return generation_; }
  void BumpGeneration() { ++generation_; }

 private:
  ScalePyramid pyramid_;
  mutable std::mutex mutex_;
  std::map<KeyframeId, Keyframe> keyframes_;
  std::map<PointId, MapPoint> points_;
  std::map<KeyframeId, std::pair<KeyframeId, Rigid3d>>
      erased_;  // id -> (parent, cam_from_parent)
  KeyframeId next_keyframe_id_ = 1;
  PointId next_point_id_ = 1;
  uint64_t generation_ = 0;
};

// A map of the atlas that tracking lost and kept, with its keyframes'
// database: what relocalisation and place recognition search besides the
// active map (slam::System owns it).
struct KeptMap {
  int serial = 0;                        // 1, 2, ... in creation order
  Map* map = nullptr;                    // emptied by a merge or a reactivation
  KeyframeDatabase* database = nullptr;  // its keyframes
};

// Place-recognition candidates pooled with their covisible keyframes
// (ORB-SLAM's score accumulation): each candidate's group is itself and those
// of its `neighbours` best covisible keyframes that are candidates too; the
// group scores the sum. Returns the best keyframe of every group whose sum
// reaches `ratio` times the best sum, in increasing id order.
std::vector<KeyframeId> GroupByCovisibility(const Map& map,
                                            const std::map<KeyframeId, double>& score,
                                            int neighbours = 10, double ratio = 0.75);

}  // namespace ptisim::slam
