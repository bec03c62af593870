#pragma once
// The global object database of PTI-SLAM (Section 3.2, eq. 2-3, and Section
// 3.2.3). Each semantic batch positions objects in its reference keyframe's
// camera frame; the map associates them with known objects (2-D reprojection
// gate, then a 3-D distance test), fuses them weighted by point count (the
// weight shaped along each viewing ray, see Options), and creates new
// objects only after three consecutive batches. Every observation stays
// bound to its reference keyframe, so when local BA or a loop closure moves
// keyframes the objects follow (Refresh).
//
// Not thread-safe: the caller serialises access. Deterministic.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"
#include "slam/semantic/grid_roi.h"

namespace ptisim::slam {

// One object positioned by one batch (Sec. 3.2.2 output), in its reference keyframe's
// frame.
struct BatchObject {
  Eigen::Vector3d centroid_ref;  // centroid, reference camera frame (SLAM units)
  std::vector<Eigen::Vector3d>
      points_ref;  // its filtered point cloud, reference camera frame
  GridRoi roi;     // the RoI it came from (reference image)
  int weight = 0;  // point count: the fusion weight of eq. 3
};

// A batch observation bound to its keyframe.
struct ObjectObservation {
  uint64_t batch = 0;               // batch index
  uint64_t reference_keyframe = 0;  // keyframe whose camera frame holds centroid_ref
  Eigen::Vector3d centroid_ref;     // kept in the keyframe frame: re-expressed when the
                                    // keyframe moves (local BA, loop closure)
  int weight = 0;                   // point count of the observation
  double radius = 0.0;              // mean distance of its points to centroid_ref
};

// A confirmed object of the global map.
struct MappedObject {
  int id = 0;                      // 1, 2, ... in creation order
  Eigen::Vector3d centroid_world;  // eq. 3 fusion of all observations, SLAM world frame
  double weight = 0.0;             // sum of observation weights
  std::vector<ObjectObservation> observations;  // every observation, in batch order
  // Batches since confirmation whose reference image should show the object
  // (centroid in front, projecting inside the image away from its border),
  // and how many of them did observe it (the found / visible ratio of map
  // point culling, applied to objects).
  int visible = 0;
  int found = 0;
};

class ObjectMap {
 public:
  struct Options {
    double association_cells =
        3.0;  // reprojected centroid within 3 cells of the RoI (3.2.3)
    double distance_ratio =
        2.0;  // mean distance to the cloud <= 2x that of the batch centroid
    int confirm_batches = 3;  // a new object needs 3 consecutive batches (3.2.3)
    // A mapped object lying inside a larger one (centroid distance plus its
    // own radius below this x the larger radius; radius = weighted mean
    // distance of the points to their centroid) is the same object seen
    // twice, and merges into it (our addition; 0 = never). A string of length
    // L has a radius of about L/4, so 2.5 merges copies of one string up to
    // 0.6 L apart: views from opposite sides of one string came 16 cm apart on
    // the default orbit, and a copy is often a small part of the string (its
    // top, seen in a few batches). Distinct strings are a string length apart.
    double merge_radius_ratio = 2.5;
    // Two objects that this many batches observed side by side (two
    // clusters of one batch, each associated with one of them) are two
    // objects and never merge (our addition; 0 = no such rule). As with the
    // 3-batch rule for new objects, once is chance (one string split in two
    // clusters, e.g. its top apart) and three times is not. On the default
    // orbit the two standing insulators of one side, 0.52 m apart and seen
    // one behind the other, were seen apart in 8 batches, then merged into
    // one object 14 cm off either.
    int keep_apart_batches = 3;
    // A confirmed object that stays unobserved through this many batches in
    // which it is in view after its confirmation is removed as a ghost (our
    // addition; 0 = never). On the default orbit a ghost behind the tower,
    // made of three consecutive wrong-depth clouds, was in view in 28 later
    // batches and found in none; every real string was re-observed within
    // its first two later batches in view, though one was then missed 35
    // times in a row (the centre string, behind the tower): hence "never
    // found" and not a found ratio.
    int cull_unfound_batches = 20;
    // How much less certain a batch centroid is along its viewing ray than
    // across it (sigma ratio; our addition, 1 = eq. 3). A batch locates an
    // object's outline in its image to a pixel or so but its depth only
    // through the direct method, and the cloud is the front surface, so its
    // centroid errs mostly along the ray. With a ratio k each observation's
    // information is weight * (I + (1/k^2 - 1) u u^T), u the ray through its
    // centroid, and the fused centroid is the information-weighted mean:
    // views from different directions then fix each other's depth, where
    // eq. 3 averages the depth errors. At k = 1 it is eq. 3 exactly. Over
    // the default orbit's 20 seeds (sweep of 82e284c) k = 10 against k = 1:
    // fused object RMSE mean 4.15 against 5.06 cm, association right in 18
    // against 19 (README, "The default orbit over 20 seeds").
    double depth_sigma_ratio = 10.0;

    // True when association_cells >= 0, distance_ratio > 0, confirm_batches >= 1,
    // merge_radius_ratio >= 0, cull_unfound_batches >= 0, keep_apart_batches >= 0,
    // depth_sigma_ratio >= 1.
    bool Check() const;
  };

  // world_from_cam of a keyframe as the map has it now; nullopt when unknown.
  using PoseLookup = std::function<std::optional<Rigid3d>(uint64_t keyframe)>;

  // What AddBatch did with each input object.
  struct BatchResult {
    std::vector<int> object_ids;  // per input object: mapped id, 0 when still a candidate
    int fused = 0;                // objects fused into an existing mapped object
    int created = 0;     // candidates confirmed by this batch (new mapped objects)
    int candidates = 0;  // objects that are (still) unconfirmed candidates
  };

  // Checks the options (a failed check is a programmer error).
  explicit ObjectMap(const Options& options);

  // Adds the objects of batch `batch` (indices increase by one per batch) whose reference
  // keyframe is `reference_keyframe` (world_from_cam `world_from_reference`), seen
  // through the pinhole `camera` (slam/core/camera.h). Associates, fuses (eq. 3), creates
  // confirmed ones. Call it for every batch, also one without objects: a candidate
  // missing a batch is dropped. Each object needs weight > 0 and a non-empty point cloud.
  BatchResult AddBatch(uint64_t batch, uint64_t reference_keyframe,
                       const Rigid3d& world_from_reference, const Camera& camera,
                       const std::vector<BatchObject>& objects);

  // Re-expresses every observation through `lookup` and re-fuses (after BA / loop
  // closure). A keyframe the lookup does not know keeps its last pose.
  void Refresh(const PoseLookup& lookup);

  // A map merge (the atlas): takes `other`'s confirmed objects under new
  // ids, after this map's, and the poses of their keyframes; its candidates
  // are dropped. Returns each taken id -> its new id. Refresh() then
  // re-expresses them through the merged map and merges the copies.
  std::map<int, int> Absorb(ObjectMap&& other);
  // Confirmed objects only, in creation order.
  const std::vector<MappedObject>& objects() const { return objects_; }
  // Every id merged away so far -> the id it lives on as.
  const std::map<int, int>& merged_ids() const { return merged_ids_; }
  // The id an object named `id` lives on as after merges; 0 once culled.
  int CurrentId(int id) const;
  // Ids removed as ghosts (see cull_unfound_batches), in removal order.
  const std::vector<int>& culled_ids() const { return culled_ids_; }
  // Unconfirmed candidates alive after the last batch.
  int pending_candidates() const { return static_cast<int>(candidates_.size()); }

 private:
  // A potential new object: seen in `batches` consecutive batches up to `last_batch`.
  struct Candidate {
    std::vector<ObjectObservation> observations;               // one per batch seen
    Eigen::Vector3d centroid_world = Eigen::Vector3d::Zero();  // eq. 3 fusion, SLAM world
    double weight = 0.0;      // sum of observation weights
    uint64_t last_batch = 0;  // batch it was last seen in
    int batches = 0;          // consecutive batches seen
  };

  // One accepted (batch object, target) pair with its centroid gap.
  struct Match {
    int object = 0;         // index into the batch objects
    int target = 0;         // index into the mapped objects or candidates
    double distance = 0.0;  // |target centroid - batch centroid|, SLAM units
  };

  // Pairs of unassigned batch objects and `targets` (world centroids) that pass
  // the Sec. 3.2.3 gates, one target per object and vice versa, smaller distance first.
  // `compatible`, when given, gets every pair that passed the gates.
  std::vector<Match> Associate(const std::vector<Eigen::Vector3d>& targets,
                               const Rigid3d& ref_from_world, const Camera& camera,
                               const std::vector<BatchObject>& objects,
                               const std::vector<bool>& assigned,
                               std::vector<Match>* compatible = nullptr) const;
  // Weighted world mean (eq. 3 over all observations, each observation's
  // weight shaped by depth_sigma_ratio) and weight sum.
  void Fuse(const std::vector<ObjectObservation>& observations,
            Eigen::Vector3d* centroid_world, double* weight) const;
  // AddBatch's steps. A mapped object that passed both gates for a batch
  // object fused into another, and took no batch object itself, is a second
  // copy of that object (our addition): CopiesOf gives those pairs (id kept,
  // id merged away), which merge after the batch (MergeCopies).
  std::vector<std::pair<int, int>> CopiesOf(const std::vector<Match>& fused,
                                            const std::vector<Match>& compatible,
                                            size_t batch_objects) const;
  // Visibility bookkeeping of the objects that existed before this batch,
  // and the culling of those in view long and never found (cull_unfound_batches).
  void CountVisibility(const std::vector<Match>& fused, const Rigid3d& ref_from_world,
                       const Camera& camera);
  // 2-3. The batch objects no mapped object took extend the candidates seen
  // in the previous batch, by the same rule, or start new ones; per batch
  // object, its candidate (-1: it fused into a mapped object).
  std::vector<int> ExtendCandidates(uint64_t batch, const Rigid3d& ref_from_world,
                                    const Camera& camera,
                                    const std::vector<BatchObject>& objects,
                                    const std::vector<ObjectObservation>& observations,
                                    std::vector<bool>* assigned);
  // 4. Candidates seen in confirm_batches consecutive batches become objects
  // (ids in batch-object order); those not seen in `batch` are dropped.
  void PromoteCandidates(uint64_t batch, const std::vector<int>& candidate_of_object,
                         BatchResult* result);
  void MergeCopies(const std::vector<std::pair<int, int>>& copies);
  // Forgets poses of keyframes no observation refers to any more.
  void ForgetUnreferencedKeyframes();
  // Re-fuses every mapped object and candidate from the keyframe poses.
  void RefuseAll();
  // Merges mapped objects lying inside a larger one (see merge_radius_ratio; the later
  // into the earlier).
  void MergeDuplicates();
  // Moves objects_[drop]'s observations into objects_[keep] (keep < drop),
  // re-fuses, erases the copy and records copy id -> kept id in merged_ids_;
  // returns true. Objects seen apart in keep_apart_batches batches are left
  // as they are (false): the veto holds for every reason to merge.
  bool MergeInto(size_t keep, size_t drop);

  Options options_;
  std::vector<MappedObject> objects_;
  std::vector<Candidate> candidates_;
  std::map<uint64_t, Rigid3d> world_from_keyframe_;  // last known pose of each keyframe
  std::optional<uint64_t> last_batch_;               // last batch index added
  std::map<int, int> merged_ids_;
  std::vector<int> culled_ids_;
  int next_id_ = 1;
};

}  // namespace ptisim::slam
