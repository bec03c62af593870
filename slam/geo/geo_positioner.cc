#include "slam/geo/geo_positioner.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "slam/core/check.h"
#include "slam/geo/object_matching.h"

namespace ptisim::slam {

bool GeoPositioner::Options::Check() const {
  return min_objects >= 3 && refit_best >= 3 && refit_after >= refit_best &&
         max_history >= refit_after && min_uav_spread_m >= 0.0 &&
         min_object_spread_m >= 0.0;
}

GeoPositioner::GeoPositioner(const Options& options, const Survey& survey)
    : options_(options), survey_(survey), fused_(survey.objects.size()) {
  PTISIM_CHECK(options_.Check());
  if (!survey_.objects.empty()) enu_frame_.emplace(survey_.origin);
}

// Algorithm 1, lines 1-9. Choices where the paper is silent (documented in
// the header too):
// - "continuous observation" counts consecutive batches with >= min_objects
//   objects that are not collinear; any other batch ends the run (and its
//   refit candidates) while the transform in use carries on (lines 11-16).
// - Before the first refit, the latest batch's own transform is in use, so
//   the current frame has an ENU pose from the first usable batch on; once
//   refined, R_gol stays in use through short runs until a refit replaces it.
// - The refit runs at every batch from the refit_after-th of a run on, over
//   the run's last max_history batches.
bool GeoPositioner::AddObservation(const GeoObservation& observation) {
  std::vector<Eigen::Vector3d> from, to;
  std::vector<bool> seen(survey_.objects.size(), false);
  for (const GeoObjectObservation& o : observation.objects) {
    PTISIM_CHECK(o.survey_index >= 0 &&
                 o.survey_index < static_cast<int>(survey_.objects.size()))
        << "survey index " << o.survey_index;
    PTISIM_CHECK(!seen[o.survey_index]) << "survey index " << o.survey_index << " twice";
    seen[o.survey_index] = true;
    fused_[o.survey_index] = o.slam_fused;
    from.push_back(o.slam_batch);
    to.push_back(survey_.objects[o.survey_index].enu_m);
  }
  if (static_cast<int>(from.size()) < options_.min_objects ||
      SecondaryExtent(to) < options_.min_object_spread_m) {
    continuous_ = 0;
    run_.clear();
    return false;
  }
  // Lines 2-4: Umeyama on the batch's objects, then the reference keyframe's
  // UAV position through that Sim(3).
  Record record;
  record.t_s = observation.t_s;
  record.enu_from_slam = FitSim3(from, to);
  record.uav_slam = observation.world_from_reference.translation;
  record.uav_enu = record.enu_from_slam * record.uav_slam;
  double sq = 0.0;
  for (size_t i = 0; i < from.size(); ++i) {
    sq += (record.enu_from_slam * from[i] - to[i]).squaredNorm();
    record.objects.emplace_back(observation.objects[i].survey_index, from[i]);
  }
  last_batch_rms_m_ = std::sqrt(sq / static_cast<double>(from.size()));
  run_.push_back(std::move(record));
  if (static_cast<int>(run_.size()) > options_.max_history) run_.erase(run_.begin());
  ++continuous_;
  if (continuous_ >= options_.refit_after) return Refit();
  if (refined_) return false;
  enu_from_slam_ = run_.back().enu_from_slam;
  refit_times_s_.clear();
  return true;
}

// Deviation of a batch's objects from the fused object map as it is now
// ("lowest object positioning deviation to the current fusion result",
// line 6): RMS over its objects, SLAM units (the ranking needs no scale).
double GeoPositioner::Deviation(const Record& record) const {
  double sq = 0.0;
  for (const auto& [index, slam_batch] : record.objects)
    sq += (slam_batch - *fused_[index]).squaredNorm();
  return std::sqrt(sq / static_cast<double>(record.objects.size()));
}

// Lines 5-7: the refit_best lowest-deviation batches of the run, Umeyama on
// their (UP_S^r, UP_E^r). If their UAV positions are nearly collinear (a
// hover, a straight pass) the rotation about that line is undetermined, so
// the lowest-deviation batch's own object fit is used instead. Even when
// they are not, an orbit arc leaves the rotation about its chord weakly
// fixed (each UP_E^r carries its batch's rotation error times the distance
// to the objects), which is why RefitFrom::kObjects exists.
bool GeoPositioner::Refit() {
  std::vector<double> deviation(run_.size());
  for (size_t r = 0; r < run_.size(); ++r) deviation[r] = Deviation(run_[r]);
  std::vector<int> order(run_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return deviation[a] < deviation[b]; });
  order.resize(std::min<size_t>(order.size(), options_.refit_best));
  std::vector<Eigen::Vector3d> uav_slam, uav_enu, object_slam, object_enu;
  refit_times_s_.clear();
  for (int r : order) {
    uav_slam.push_back(run_[r].uav_slam);
    uav_enu.push_back(run_[r].uav_enu);
    refit_times_s_.push_back(run_[r].t_s);
    for (const auto& [index, slam_batch] : run_[r].objects) {
      object_slam.push_back(slam_batch);
      object_enu.push_back(survey_.objects[index].enu_m);
    }
  }
  if (options_.refit_from == Options::RefitFrom::kObjects) {
    // Not the paper's line 7: every object of the chosen batches, at once.
    enu_from_slam_ = FitSim3(object_slam, object_enu);
    refined_ = true;
    return true;
  }
  if (SecondaryExtent(uav_enu) < options_.min_uav_spread_m) {
    enu_from_slam_ = run_[order[0]].enu_from_slam;
    refit_times_s_.resize(1);
    refined_ = false;
    return true;
  }
  enu_from_slam_ = FitSim3(uav_slam, uav_enu);
  refined_ = true;
  return true;
}

std::optional<Rigid3d> GeoPositioner::EnuFromSlamPose(
    const Rigid3d& world_from_cam) const {
  if (!enu_from_slam_) return std::nullopt;
  const Sim3d& t = *enu_from_slam_;
  // A similarity keeps angles: the camera's ENU rotation is R * R_wc and its
  // position s R c + t (line 8: UP_E^c = <R_gol, s_gol UP_S^c> + t_gol).
  return Rigid3d(t.rotation * world_from_cam.rotation, t * world_from_cam.translation);
}

std::optional<Wgs84> GeoPositioner::ToWgs84(const Eigen::Vector3d& enu_m) const {
  if (!enu_frame_) return std::nullopt;
  return enu_frame_->ToWgs84(enu_m);
}

}  // namespace ptisim::slam
