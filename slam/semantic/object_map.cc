#include "slam/semantic/object_map.h"

#include <algorithm>
#include <iterator>
#include <set>
#include <tuple>

#include <Eigen/Cholesky>

#include "slam/core/check.h"

namespace ptisim::slam {

bool ObjectMap::Options::Check() const {
  return association_cells >= 0.0 && distance_ratio > 0.0 && confirm_batches >= 1 &&
         merge_radius_ratio >= 0.0 && cull_unfound_batches >= 0 &&
         keep_apart_batches >= 0 && depth_sigma_ratio >= 1.0;
}

ObjectMap::ObjectMap(const Options& options) : options_(options) {
  PTISIM_CHECK(options_.Check());
}

namespace {

// An object counts as visible in a batch when its centroid projects at least
// this fraction of the image width inside the border (RoIs touching the
// border are not positioned, Sec. 4.4).
constexpr double kVisibleMargin = 0.1;

// Batches that observed both objects (observation lists in batch order).
int SharedBatches(const std::vector<ObjectObservation>& a,
                  const std::vector<ObjectObservation>& b) {
  int shared = 0;
  auto i = a.begin(), j = b.begin();
  while (i != a.end() && j != b.end()) {
    if (i->batch == j->batch) {
      ++shared;
      ++i;
      ++j;
    } else if (i->batch < j->batch) {
      ++i;
    } else {
      ++j;
    }
  }
  return shared;
}

// Mean Euclidean distance from `p` to the points of `cloud` (non-empty).
double MeanDistance(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& cloud) {
  double sum = 0.0;
  for (const Eigen::Vector3d& q : cloud) sum += (p - q).norm();
  return sum / static_cast<double>(cloud.size());
}

}  // namespace

std::vector<ObjectMap::Match> ObjectMap::Associate(
    const std::vector<Eigen::Vector3d>& targets, const Rigid3d& ref_from_world,
    const Camera& camera, const std::vector<BatchObject>& objects,
    const std::vector<bool>& assigned, std::vector<Match>* compatible) const {
  // The batch centroid's own mean distance to its cloud: the yardstick of the
  // 3-D test, computed once per object.
  std::vector<double> own_distance(objects.size(), 0.0);
  for (size_t i = 0; i < objects.size(); ++i) {
    if (!assigned[i])
      own_distance[i] = MeanDistance(objects[i].centroid_ref, objects[i].points_ref);
  }

  std::vector<Match> pairs;
  for (size_t t = 0; t < targets.size(); ++t) {
    // Sec. 3.2.3, 2-D suggestion: "the global centroids of objects are
    // reprojected into the reference frame image to identify the centroids
    // within three grids of the RoI".
    const Eigen::Vector3d target_ref = ref_from_world * targets[t];
    const std::optional<Eigen::Vector2d> pixel = camera.ImgFromCam(target_ref);
    if (!pixel) continue;  // behind the reference camera
    for (size_t i = 0; i < objects.size(); ++i) {
      if (assigned[i]) continue;
      if (CellDistance(objects[i].roi, *pixel) > options_.association_cells) continue;
      // Sec. 3.2.3, 3-D verification: the global centroid's average distance to
      // the reference point cloud must not exceed twice that of the batch
      // centroid. A second object 1 m behind or beside the first, which
      // reprojects into the same RoI in a cluttered view, fails this test.
      const double target_distance = MeanDistance(target_ref, objects[i].points_ref);
      if (target_distance > options_.distance_ratio * own_distance[i]) continue;
      pairs.push_back({static_cast<int>(i), static_cast<int>(t),
                       (target_ref - objects[i].centroid_ref).norm()});
    }
  }

  // One target per batch object and vice versa: conflicts go to the smaller
  // centroid gap (greedy, ties by index, so the result is deterministic).
  std::sort(pairs.begin(), pairs.end(), [](const Match& a, const Match& b) {
    return std::tie(a.distance, a.object, a.target) <
           std::tie(b.distance, b.object, b.target);
  });
  if (compatible != nullptr) *compatible = pairs;
  std::vector<bool> object_used(objects.size(), false);
  std::vector<bool> target_used(targets.size(), false);
  std::vector<Match> matches;
  for (const Match& pair : pairs) {
    if (object_used[pair.object] || target_used[pair.target]) continue;
    object_used[pair.object] = true;
    target_used[pair.target] = true;
    matches.push_back(pair);
  }
  return matches;
}

void ObjectMap::Fuse(const std::vector<ObjectObservation>& observations,
                     Eigen::Vector3d* centroid_world, double* weight) const {
  // Eq. 2 puts each observation in the SLAM frame through its keyframe's
  // current pose; eq. 3 applied observation by observation is the weighted
  // mean of all of them, computed at once so that it can be redone whenever a
  // keyframe moves. With depth_sigma_ratio k > 1 the scalar weight w becomes
  // the matrix w (I + (1/k^2 - 1) u u^T) (see Options).
  const double along_ray =
      1.0 / (options_.depth_sigma_ratio * options_.depth_sigma_ratio);
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  for (const ObjectObservation& observation : observations) {
    const Rigid3d& world_from_keyframe =
        world_from_keyframe_.at(observation.reference_keyframe);
    const Eigen::Vector3d ray =
        world_from_keyframe.rotation * observation.centroid_ref.normalized();
    const Eigen::Matrix3d shaped =
        observation.weight *
        (Eigen::Matrix3d::Identity() + (along_ray - 1.0) * ray * ray.transpose());
    information += shaped;
    sum += shaped * (world_from_keyframe * observation.centroid_ref);
    weight_sum += observation.weight;
  }
  PTISIM_CHECK(weight_sum > 0.0);
  // Each term is positive definite, so the sum is too; at k = 1 it is
  // weight_sum I and this is sum / weight_sum.
  *centroid_world = information.ldlt().solve(sum);
  *weight = weight_sum;
}

void ObjectMap::RefuseAll() {
  for (MappedObject& object : objects_) {
    Fuse(object.observations, &object.centroid_world, &object.weight);
  }
  for (Candidate& candidate : candidates_) {
    Fuse(candidate.observations, &candidate.centroid_world, &candidate.weight);
  }
}

ObjectMap::BatchResult ObjectMap::AddBatch(uint64_t batch, uint64_t reference_keyframe,
                                           const Rigid3d& world_from_reference,
                                           const Camera& camera,
                                           const std::vector<BatchObject>& objects) {
  PTISIM_CHECK(camera.Check());
  PTISIM_CHECK(!last_batch_ || batch > *last_batch_)
      << "batch " << batch << " after " << *last_batch_;
  for (const BatchObject& object : objects) {
    PTISIM_CHECK(object.weight > 0 && !object.points_ref.empty())
        << "batch objects need points (weight " << object.weight << ")";
  }
  last_batch_ = batch;
  // A keyframe that was a reference before may have moved since: re-fuse.
  const bool known_keyframe = world_from_keyframe_.count(reference_keyframe) > 0;
  world_from_keyframe_[reference_keyframe] = world_from_reference;
  if (known_keyframe) RefuseAll();
  const Rigid3d ref_from_world = world_from_reference.Inverse();

  const int n = static_cast<int>(objects.size());
  BatchResult result;
  result.object_ids.assign(n, 0);
  std::vector<bool> assigned(n, false);
  std::vector<ObjectObservation> observations;
  for (const BatchObject& object : objects)
    observations.push_back({batch, reference_keyframe, object.centroid_ref, object.weight,
                            MeanDistance(object.centroid_ref, object.points_ref)});

  // 1. Known objects: associate (Sec. 3.2.3) and fuse (eq. 2-3).
  std::vector<Eigen::Vector3d> targets;
  for (const MappedObject& object : objects_) targets.push_back(object.centroid_world);
  std::vector<Match> compatible;
  const std::vector<Match> fused =
      Associate(targets, ref_from_world, camera, objects, assigned, &compatible);
  const std::vector<std::pair<int, int>> copies =
      CopiesOf(fused, compatible, objects.size());
  for (const Match& match : fused) {
    MappedObject& object = objects_[match.target];
    object.observations.push_back(observations[match.object]);
    Fuse(object.observations, &object.centroid_world, &object.weight);
    assigned[match.object] = true;
    result.object_ids[match.object] = object.id;
    ++result.fused;
  }
  CountVisibility(fused, ref_from_world, camera);

  const std::vector<int> candidate_of_object =
      ExtendCandidates(batch, ref_from_world, camera, objects, observations, &assigned);
  PromoteCandidates(batch, candidate_of_object, &result);
  MergeCopies(copies);
  MergeDuplicates();
  for (int& id : result.object_ids) id = CurrentId(id);
  ForgetUnreferencedKeyframes();
  return result;
}

std::vector<int> ObjectMap::ExtendCandidates(
    uint64_t batch, const Rigid3d& ref_from_world, const Camera& camera,
    const std::vector<BatchObject>& objects,
    const std::vector<ObjectObservation>& observations, std::vector<bool>* assigned) {
  // 2. Candidates seen in the previous batch, by the same rule against their
  // fused position. Sec. 3.2.3 asks for three *consecutive* batches, so a
  // candidate that missed a batch (or whose batch index is not the previous
  // one) cannot be extended; it is dropped below and a re-sighting starts a new
  // candidate.
  const int n = static_cast<int>(objects.size());
  std::vector<int> candidate_of_object(n, -1);
  std::vector<Eigen::Vector3d> targets;
  std::vector<int> target_candidate;
  for (size_t c = 0; c < candidates_.size(); ++c) {
    if (candidates_[c].last_batch + 1 != batch) continue;
    targets.push_back(candidates_[c].centroid_world);
    target_candidate.push_back(static_cast<int>(c));
  }
  for (const Match& match :
       Associate(targets, ref_from_world, camera, objects, *assigned)) {
    Candidate& candidate = candidates_[target_candidate[match.target]];
    candidate.observations.push_back(observations[match.object]);
    Fuse(candidate.observations, &candidate.centroid_world, &candidate.weight);
    candidate.last_batch = batch;
    ++candidate.batches;
    (*assigned)[match.object] = true;
    candidate_of_object[match.object] = target_candidate[match.target];
  }

  // 3. Unmatched objects start candidates ("temporarily recorded as potential
  // new objects").
  for (int i = 0; i < n; ++i) {
    if ((*assigned)[i]) continue;
    Candidate candidate;
    candidate.observations.push_back(observations[i]);
    Fuse(candidate.observations, &candidate.centroid_world, &candidate.weight);
    candidate.last_batch = batch;
    candidate.batches = 1;
    candidate_of_object[i] = static_cast<int>(candidates_.size());
    candidates_.push_back(std::move(candidate));
  }

  return candidate_of_object;
}

std::vector<std::pair<int, int>> ObjectMap::CopiesOf(const std::vector<Match>& fused,
                                                     const std::vector<Match>& compatible,
                                                     size_t batch_objects) const {
  std::vector<std::pair<int, int>> copies;  // (id kept, id merged away)
  std::vector<int> target_of_object(batch_objects, -1);
  std::vector<bool> target_fused(objects_.size(), false);
  for (const Match& match : fused) {
    target_of_object[match.object] = match.target;
    target_fused[match.target] = true;
  }
  for (const Match& pair : compatible) {
    const int other = target_of_object[pair.object];
    if (other < 0 || other == pair.target || target_fused[pair.target]) continue;
    const int a = objects_[other].id, b = objects_[pair.target].id;
    copies.push_back({std::min(a, b), std::max(a, b)});
  }
  return copies;
}

void ObjectMap::CountVisibility(const std::vector<Match>& fused,
                                const Rigid3d& ref_from_world, const Camera& camera) {
  // An object observed now counts as visible and found wherever it
  // projects, so it is never culled in a batch that observed it.
  std::vector<bool> observed(objects_.size(), false);
  for (const Match& match : fused) observed[match.target] = true;
  for (size_t k = 0; k < objects_.size(); ++k) {
    MappedObject& object = objects_[k];
    const std::optional<Eigen::Vector2d> pixel =
        camera.ImgFromCam(ref_from_world * object.centroid_world);
    const bool in_view = pixel && camera.InImage(*pixel, kVisibleMargin * camera.width);
    if (!in_view && !observed[k]) continue;
    ++object.visible;
    object.found += observed[k];
  }

  // Objects in view that long and never observed again were never there.
  if (options_.cull_unfound_batches > 0) {
    const auto unfound = [&](const MappedObject& object) {
      return object.found == 0 && object.visible >= options_.cull_unfound_batches;
    };
    for (const MappedObject& object : objects_) {
      if (unfound(object)) culled_ids_.push_back(object.id);
    }
    objects_.erase(std::remove_if(objects_.begin(), objects_.end(), unfound),
                   objects_.end());
  }
}

void ObjectMap::PromoteCandidates(uint64_t batch,
                                  const std::vector<int>& candidate_of_object,
                                  BatchResult* result) {
  std::vector<bool> promoted(candidates_.size(), false);
  for (size_t i = 0; i < candidate_of_object.size(); ++i) {
    const int c = candidate_of_object[i];
    if (c < 0) continue;
    Candidate& candidate = candidates_[c];
    if (candidate.batches < options_.confirm_batches) {
      ++result->candidates;
      continue;
    }
    MappedObject object;
    object.id = next_id_++;
    object.centroid_world = candidate.centroid_world;
    object.weight = candidate.weight;
    object.observations = std::move(candidate.observations);
    objects_.push_back(std::move(object));
    promoted[c] = true;
    result->object_ids[i] = objects_.back().id;
    ++result->created;
  }
  std::vector<Candidate> alive;
  for (size_t c = 0; c < candidates_.size(); ++c) {
    if (!promoted[c] && candidates_[c].last_batch == batch) {
      alive.push_back(std::move(candidates_[c]));
    }
  }
  candidates_ = std::move(alive);
}

void ObjectMap::MergeCopies(const std::vector<std::pair<int, int>>& copies) {
  const auto index_of = [&](int id) {
    for (size_t k = 0; k < objects_.size(); ++k)
      if (objects_[k].id == id) return static_cast<int>(k);
    return -1;
  };
  for (const auto& [keep, drop] : copies) {
    const int i = index_of(CurrentId(keep)), j = index_of(CurrentId(drop));
    if (i >= 0 && j >= 0 && i != j) MergeInto(std::min(i, j), std::max(i, j));
  }
}

void ObjectMap::ForgetUnreferencedKeyframes() {
  std::set<uint64_t> referenced;
  for (const MappedObject& object : objects_) {
    for (const ObjectObservation& o : object.observations)
      referenced.insert(o.reference_keyframe);
  }
  for (const Candidate& candidate : candidates_) {
    for (const ObjectObservation& o : candidate.observations) {
      referenced.insert(o.reference_keyframe);
    }
  }
  for (auto it = world_from_keyframe_.begin(); it != world_from_keyframe_.end();) {
    it = referenced.count(it->first) > 0 ? std::next(it) : world_from_keyframe_.erase(it);
  }
}

void ObjectMap::Refresh(const PoseLookup& lookup) {
  for (auto& [keyframe, world_from_keyframe] : world_from_keyframe_) {
    if (const std::optional<Rigid3d> pose = lookup(keyframe)) world_from_keyframe = *pose;
  }
  RefuseAll();
  MergeDuplicates();
}

std::map<int, int> ObjectMap::Absorb(ObjectMap&& other) {
  std::map<int, int> new_id;
  for (MappedObject& object : other.objects_) {
    new_id[object.id] = next_id_;
    object.id = next_id_++;
    objects_.push_back(std::move(object));
  }
  for (const auto& [keyframe, pose] : other.world_from_keyframe_)
    world_from_keyframe_.emplace(keyframe, pose);
  other = ObjectMap(other.options_);
  return new_id;
}

bool ObjectMap::MergeInto(size_t keep, size_t drop) {
  PTISIM_CHECK(keep < drop && drop < objects_.size());
  MappedObject& kept = objects_[keep];
  const MappedObject& copy = objects_[drop];
  if (options_.keep_apart_batches > 0 &&
      SharedBatches(kept.observations, copy.observations) >= options_.keep_apart_batches)
    return false;
  for (const ObjectObservation& o : copy.observations) kept.observations.push_back(o);
  std::stable_sort(kept.observations.begin(), kept.observations.end(),
                   [](const ObjectObservation& a, const ObjectObservation& b) {
                     return a.batch < b.batch;
                   });
  Fuse(kept.observations, &kept.centroid_world, &kept.weight);
  // Both copies were visible in the same batches; either may have been found.
  kept.visible = std::max(kept.visible, copy.visible);
  kept.found = std::min(kept.visible, kept.found + copy.found);
  merged_ids_[copy.id] = kept.id;
  for (auto& [from, to] : merged_ids_)
    if (to == copy.id) to = kept.id;
  objects_.erase(objects_.begin() + static_cast<std::ptrdiff_t>(drop));
  return true;
}

int ObjectMap::CurrentId(int id) const {
  const auto it = merged_ids_.find(id);
  const int current = it == merged_ids_.end() ? id : it->second;
  return std::find(culled_ids_.begin(), culled_ids_.end(), current) != culled_ids_.end()
             ? 0
             : current;
}

// Our addition to Sec. 3.2.3: the one-to-one association can leave part of a
// string (a second cluster of its RoI, a view from behind) unmatched, and three
// such batches make a second copy of the object; a loop closure can also bring
// two copies together. A copy lies inside the larger object's cloud: its
// centroid distance plus its own radius stays below ratio x the larger radius.
// Distinct strings are a string length apart.
void ObjectMap::MergeDuplicates() {
  if (options_.merge_radius_ratio <= 0.0) return;
  const auto radius = [](const MappedObject& o) {
    double sum = 0.0, weight = 0.0;
    for (const ObjectObservation& obs : o.observations) {
      sum += obs.weight * obs.radius;
      weight += obs.weight;
    }
    return weight > 0.0 ? sum / weight : 0.0;
  };
  bool again = true;
  while (again) {
    again = false;
    for (size_t i = 0; i < objects_.size() && !again; ++i) {
      for (size_t j = i + 1; j < objects_.size() && !again; ++j) {
        const double ri = radius(objects_[i]), rj = radius(objects_[j]);
        const double distance =
            (objects_[i].centroid_world - objects_[j].centroid_world).norm();
        if (distance + std::min(ri, rj) >= options_.merge_radius_ratio * std::max(ri, rj))
          continue;
        again = MergeInto(i, j);
      }
    }
  }
}

}  // namespace ptisim::slam
