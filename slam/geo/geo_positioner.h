#pragma once
// Object-based geographical UAV positioning, Algorithm 1 of Section 3.3:
// each batch (reference keyframe) with >= 3 associated objects gives a Sim(3)
// from its objects in SLAM to their surveyed ENU positions, hence the UAV's
// ENU position at the reference keyframe; after 12 continuous such batches,
// the five whose objects deviate least from the fused object map refit
// R_gol, t_gol, s_gol on the UAV positions (SLAM -> ENU); any SLAM pose then
// maps to ENU and WGS84. With no objects in view the last transform carries
// on (lines 11-16).

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slam/core/geodetic.h"
#include "slam/core/transform.h"
#include "slam/geo/survey.h"

namespace ptisim::slam {

// One object of a batch, associated with a surveyed object.
struct GeoObjectObservation {
  int survey_index = 0;  // index into Survey::objects
  Eigen::Vector3d slam_batch =
      Eigen::Vector3d::Zero();  // this batch's estimate, SLAM world
  Eigen::Vector3d slam_fused =
      Eigen::Vector3d::Zero();  // object map's fused estimate now
};

// One batch (reference keyframe) of the semantic-positioning thread.
struct GeoObservation {
  double t_s = 0.0;                           // time of the reference keyframe, seconds
  Rigid3d world_from_reference;               // SLAM pose of the reference keyframe
  std::vector<GeoObjectObservation> objects;  // associated objects, distinct survey_index
};

class GeoPositioner {
 public:
  struct Options {
    int min_objects = 3;   // objects a batch needs for its Umeyama fit (line 1)
    int refit_after = 12;  // continuous observations before the refit (line 5)
    int refit_best = 5;    // lowest-deviation observations the refit uses (line 6)
    // The refit's UAV positions (ENU) must spread this far off their main
    // line (RMS along the second principal axis, m), else the rotation about
    // that line is undetermined (e.g. hovering) and the per-batch fit is used.
    double min_uav_spread_m = 0.5;
    // A batch whose surveyed objects spread less than this (same measure, m)
    // is collinear and cannot fix the rotation: it counts as too few objects.
    double min_object_spread_m = 0.1;
    int max_history = 100;  // most recent observations of a run kept as refit candidates
    // What the refit (line 7) fits on. kUavPositions is the paper's
    // umeyama(UP_S^ri, UP_E^ri); kObjects fits the same chosen batches'
    // objects (slam_batch -> survey ENU) instead, which does not depend on
    // how the UAV positions are spread and is several times more accurate in
    // tests/slam/geo/geo_positioner_test.cc (see its printed numbers).
    enum class RefitFrom { kUavPositions, kObjects };
    RefitFrom refit_from = RefitFrom::kUavPositions;
    // min_objects >= 3, refit_best >= 3, refit_after >= refit_best,
    // max_history >= refit_after, spreads >= 0.
    bool Check() const;
  };

  // `survey` is copied; observation survey indices refer to its objects.
  GeoPositioner(const Options& options, const Survey& survey);

  // Algorithm 1 lines 1-9 for one batch: with >= min_objects objects,
  // Umeyama(objects SLAM -> ENU) gives the UAV's ENU position at the
  // reference keyframe; from the refit_after-th continuous observation on,
  // the refit_best with the lowest object deviation from the fused result
  // refit the transform from their (UAV SLAM, UAV ENU) positions (or, when
  // those are collinear, take the best one's own fit). Before the first
  // refit the latest per-batch transform is in use; once refined, R_gol
  // stays in use through later short runs. A batch with too few or collinear
  // objects ends the run; the transform carries on. Returns true when it
  // updated the transform in use.
  bool AddObservation(const GeoObservation& observation);

  // Lines 8/15: enu_from_cam for a SLAM pose world_from_cam; nullopt until
  // the first batch with enough objects.
  std::optional<Rigid3d> EnuFromSlamPose(const Rigid3d& world_from_cam) const;
  // WGS84 of an ENU point of the survey's frame; nullopt for an empty survey
  // (no ENU origin known).
  std::optional<Wgs84> ToWgs84(const Eigen::Vector3d& enu_m) const;
  // The transform in use (R_gol, t_gol, s_gol once refined).
  std::optional<Sim3d> enu_from_slam() const { return enu_from_slam_; }
  // Consecutive batches with enough (non-collinear) objects, up to now.
  int continuous_observations() const { return continuous_; }
  // Whether the transform in use comes from the refit (line 7), not a fallback.
  bool refined() const { return refined_; }
  // Times (t_s) of the observations the last refit chose, lowest deviation
  // first; after a degenerate fallback, the one whose fit is in use.
  const std::vector<double>& refit_times_s() const { return refit_times_s_; }
  // RMS object residual (ENU metres) of the latest usable batch's own fit.
  double last_batch_rms_m() const { return last_batch_rms_m_; }

 private:
  // A usable batch, kept while its run of continuous observations lasts.
  struct Record {
    double t_s = 0.0;
    Eigen::Vector3d uav_slam = Eigen::Vector3d::Zero();    // UP_S^r
    Eigen::Vector3d uav_enu = Eigen::Vector3d::Zero();     // UP_E^r (line 4)
    Sim3d enu_from_slam;                                   // the batch's own fit (line 3)
    std::vector<std::pair<int, Eigen::Vector3d>> objects;  // (survey index, slam_batch)
  };

  bool Refit();
  double Deviation(const Record& record) const;

  Options options_;
  Survey survey_;
  std::optional<EnuFrame> enu_frame_;  // about survey_.origin; none for an empty survey
  std::vector<Record> run_;            // current run of continuous observations
  std::vector<std::optional<Eigen::Vector3d>>
      fused_;  // latest fused estimate per survey object
  std::optional<Sim3d> enu_from_slam_;
  int continuous_ = 0;
  bool refined_ = false;
  std::vector<double> refit_times_s_;
  double last_batch_rms_m_ = 0.0;
};

}  // namespace ptisim::slam
