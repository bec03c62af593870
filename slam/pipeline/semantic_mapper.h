#pragma once
// The semantic-positioning thread's work (Section 3.2, Figure 4): keyframes
// arrive with their segmentation; every new keyframe closes a batch of the
// last N, whose first keyframe is the reference. The batch's grid RoIs are
// depth-estimated by the fusion-based direct method, positioned (statistical
// filter + centroid), associated with and fused into the object map, and -
// with a survey - drive object-based geographical positioning (Section 3.3).
// Objects stay bound to their reference keyframes: every batch re-expresses
// them through the map's current keyframe poses.
//
// Not thread-safe: the semantic thread calls Process(); readers take a
// Snapshot() under the caller's lock.

#include <deque>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/core/camera.h"
#include "slam/core/geodetic.h"
#include "slam/core/time.h"
#include "slam/geo/geo_positioner.h"
#include "slam/geo/gnss_prior.h"
#include "slam/geo/object_matching.h"
#include "slam/geo/survey.h"
#include "slam/geo/survey_association.h"
#include "slam/map/map.h"
#include "slam/semantic/batch_positioning.h"
#include "slam/semantic/direct_depth.h"
#include "slam/semantic/grid_roi.h"
#include "slam/semantic/object_map.h"

namespace ptisim::slam {

// Where the SLAM-to-ENU transform comes from.
enum class GeoSource {
  kAlgorithm1,  // the paper: per-batch objects, refit on UAV positions (Section 3.3)
  kObjectMap,   // ours: Umeyama on every associated object of the fused map, each batch
};
GeoSource ParseGeoSource(const std::string& name);  // "algorithm1" | "object_map"
const char* GeoSourceName(GeoSource source);

// How batches are formed.
enum class DepthWindow {
  kSliding,   // the paper: each keyframe closes a batch of the last N (Section 3.2)
  kLongTerm,  // ablation: one reference tracked over all later keyframes until
              // `long_term_keyframes` have passed (LSD-SLAM / REMODE style)
};
DepthWindow ParseDepthWindow(const std::string& name);  // "sliding" | "long_term"
const char* DepthWindowName(DepthWindow window);

struct SemanticOptions {
  bool enabled = true;  // run the segmentation and semantic threads
  // The class the segmenter's nonzero pixels show: the class of every mapped
  // object, and the only surveyed class the geo association uses.
  std::string segment_class = "insulator";
  int window = 10;  // N, keyframes per batch (Section 4.5.1)
  DepthWindow depth_window = DepthWindow::kSliding;
  int long_term_keyframes = 30;  // kLongTerm: later keyframes per reference
  // A keyframe joins the window only once the camera has moved this share of
  // the scene depth since the last one that did (see semantic_mapper.cc).
  double min_baseline_x_depth = 0.05;
  // Depth is estimated for segmented pixels of the RoIs grown by this many
  // pixels; -1: for every pixel of the RoI cells.
  int segment_margin_px = 1;
  // d_ini of a RoI: the median depth of the map points its segmented pixels
  // cover when it has at least this many, else the keyframe's median depth.
  int min_prior_points = 5;
  // A RoI's cloud splits into objects where points are farther apart than this
  // share of its d_ini (strings overlapping in the image); clusters under
  // `min_cluster_share` of the largest are dropped.
  double cluster_tolerance_x_depth = 0.03;
  double min_cluster_share = 0.5;
  GridRoiOptions roi;                   // Section 3.2 grid RoIs
  DirectDepthOptions depth;             // Section 3.2.1
  BatchPositioningOptions positioning;  // Section 3.2.2
  ObjectMap::Options objects;           // Section 3.2.3
  ObjectMatchingOptions matching;       // SLAM-to-survey association
  GnssPriorOptions gnss_prior;          // GNSS choosing among ambiguous associations
  GeoPositioner::Options geo;           // Algorithm 1
  // kObjectMap measured 11.7 cm RMSE on the default orbit against 36 cm for
  // kAlgorithm1 (whose refit on five UAV positions along an arc leaves the
  // rotation about the arc's chord loose): see README, PTI-SLAM semantic.
  GeoSource geo_source = GeoSource::kObjectMap;
  bool Check() const;
};

// A keyframe as the semantic thread receives it.
struct SemanticKeyframe {
  KeyframeId id = kNoId;
  TimestampNs t_ns = 0;
  cv::Mat gray;  // the tracked image
  cv::Mat mask;  // the segmenter's output (nonzero = insulator)
  double segmentation_ms = 0.0;
};

// One RoI of a batch's reference keyframe and what became of it.
struct BatchObjectRecord {
  Eigen::Vector2d roi_centre_px = Eigen::Vector2d::Zero();
  int roi_cells = 0;
  bool touches_border = false;  // not used for positioning (Section 4.4)
  int depth_points = 0;         // semi-dense points estimated in the RoI
  int weight = 0;               // points after the statistical filter (0: not positioned)
  Eigen::Vector3d centroid_ref = Eigen::Vector3d::Zero();  // reference camera frame
  Eigen::Vector3d raw_centroid_ref =
      Eigen::Vector3d::Zero();  // before the filter (Table 3)
  int object_id = 0;            // mapped object it fused into (0: candidate or none)
};

// One batch.
struct BatchRecord {
  uint64_t batch = 0;
  KeyframeId reference = kNoId;
  TimestampNs t_ns = 0;                    // of the reference keyframe
  int keyframes = 0;                       // in the batch, reference included
  std::vector<TimestampNs> keyframe_t_ns;  // those with a pose, reference first
  Rigid3d world_from_reference;  // as the map has it now (Snapshot), else at the batch
  std::vector<BatchObjectRecord> objects;
  DirectDepthStats depth_stats;
  double depth_ms = 0.0, positioning_ms = 0.0, total_ms = 0.0;
};

// A mapped object with its semi-dense cloud, in the SLAM world frame now.
struct ObjectSnapshot {
  MappedObject object;
  std::vector<Eigen::Vector3d> cloud_world;  // all its batches' filtered points
  int survey_index = -1;                     // associated surveyed object, -1: none
};

struct SemanticSnapshot {
  std::vector<ObjectSnapshot> objects;
  std::vector<BatchRecord> batches;
  std::vector<double> segmentation_ms;
  int pending_candidates = 0;
  int culled = 0;  // objects removed as never re-observed (ObjectMap::culled_ids)
  int keyframes_skipped = 0;    // too close to the previous one (min_baseline_x_depth)
  std::string object_class;     // SemanticOptions::segment_class
  ObjectMatch match;            // the latest SLAM-to-survey association
  int association_changes = 0;  // good associations replaced, a pair dropped or changed
  // Of those, the GNSS fixes' choices they no longer backed (SurveyAssociation),
  // and why the last one was withdrawn.
  int association_withdrawals = 0;
  std::string last_withdrawal;
  std::optional<Sim3d> enu_from_slam;  // Algorithm 1's transform in use
  bool geo_refined = false;            // R_gol etc. from the 12-observation rule
};

class SemanticMapper {
 public:
  // `camera` as tracked; `map` is read under its lock; `survey` may be empty;
  // `gnss` (may be null) is read up to the latest keyframe's time.
  SemanticMapper(const Camera& camera, const SemanticOptions& options, const Map* map,
                 std::optional<Survey> survey, const GnssLog* gnss = nullptr);

  // Adds a keyframe; runs the batch it closes. Returns true when a batch ran.
  bool Process(SemanticKeyframe keyframe);
  // Re-expresses the objects through the current keyframe poses.
  void Refresh();

  // The objects of one map, bound to its keyframes (the atlas keeps them
  // with a map tracking lost).
  struct BoundCloud {  // a batch object's filtered cloud, bound to its keyframe
    KeyframeId reference = kNoId;
    int object_id = 0;
    std::vector<Eigen::Vector3d> points_ref;
  };
  struct MapObjects {
    ObjectMap objects{ObjectMap::Options{}};
    std::vector<BoundCloud> clouds;
    std::set<size_t> batches;  // indices of the batch records positioned in it
  };
  // Tracking starts a new map: its objects are handed over, the batch window
  // and the association start afresh. The records (batches, timings) stay.
  MapObjects StartMap();
  // Another map was merged into this one (its keyframes are in `map` now):
  // its objects join, are re-expressed, merged with their copies and
  // associated again with the fixes until `t_ns`.
  void AbsorbMap(MapObjects other, TimestampNs t_ns);

  SemanticSnapshot Snapshot() const;
  // The transform of Algorithm 1 in use (SLAM world -> ENU), nullopt before.
  std::optional<Sim3d> EnuFromSlam() const;

 private:
  struct WindowKeyframe {
    KeyframeId id = kNoId;
    TimestampNs t_ns = 0;
    cv::Mat gray;  // undistorted
    cv::Mat mask;  // undistorted
    double scene_depth = 0.0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // camera centre when it arrived
    // Its map points as it arrived: undistorted pixel and depth (camera z).
    std::vector<std::pair<Eigen::Vector2d, double>> sparse;
  };
  bool BatchReady() const;
  void RunBatch();
  void Undistort(cv::Mat* gray, cv::Mat* mask) const;
  std::vector<double> PriorDepths(const WindowKeyframe& reference,
                                  const std::vector<GridRoi>& rois,
                                  const cv::Mat& depth_mask) const;
  // RunBatch's steps. The window's keyframes as the map has them now (local
  // BA has refined the older ones): the reference, and the later ones that
  // still exist; their times into `record`.
  void WindowViews(BatchRecord* record, DepthView* reference,
                   std::vector<DepthView>* later) const;
  // The fusion-based direct depth of `depth_mask`'s pixels (Section 3.2.1),
  // each RoI starting from its prior depth; none when the mask is empty.
  std::vector<DepthPixel> RestoreDepths(const DepthView& reference,
                                        const std::vector<DepthView>& later,
                                        const std::vector<GridRoi>& rois,
                                        const cv::Mat& depth_mask,
                                        const std::vector<double>& prior,
                                        BatchRecord* record) const;
  // The pixels whose depth a batch restores: the segmented area of the
  // reference's RoIs not touching the border (see RunBatch).
  cv::Mat DepthMask(const WindowKeyframe& reference,
                    const std::vector<GridRoi>& rois) const;
  // Within-batch positioning per RoI (Section 3.2.2): each RoI's record
  // (one per depth cluster) into `record`, and the positioned objects with
  // the index of their record in `record_of`.
  void PositionRois(const std::vector<GridRoi>& rois,
                    const std::vector<DepthPixel>& pixels,
                    const std::vector<double>& prior, BatchRecord* record,
                    std::vector<BatchObject>* batch_objects,
                    std::vector<size_t>* record_of) const;
  ObjectMap::PoseLookup Lookup() const;
  void StartGeo();  // a fresh association and Algorithm 1, with a survey
  void UpdateGeo(const BatchRecord& record, const Rigid3d& world_from_reference);
  // UpdateGeo's association of the object map with the survey (the fixes
  // until `t_ns` may choose), and the object-map fit: the survey object of
  // each associated object id, nullopt while no association holds.
  std::optional<std::map<int, int>> Reassociate(TimestampNs t_ns);
  // The fixes until `t_ns` in the survey's ENU frame, and the map's keyframe
  // centres until then.
  GnssEvidence Evidence(TimestampNs t_ns);

  Camera camera_;   // as tracked
  Camera pinhole_;  // the same without distortion
  cv::Mat undistort_x_, undistort_y_;
  SemanticOptions options_;
  const Map* map_;
  std::optional<Survey> survey_;
  std::optional<EnuFrame> survey_enu_;  // the survey's ENU frame
  const GnssLog* gnss_;
  std::vector<GnssFix> gnss_enu_;  // gnss_'s fixes read so far, in the survey's frame
  std::deque<WindowKeyframe> window_;
  int keyframes_skipped_ = 0;
  ObjectMap objects_;
  std::vector<BoundCloud> clouds_;
  std::vector<BatchRecord> batches_;
  std::set<size_t> map_batches_;  // indices of those positioned in this map
  std::vector<double> segmentation_ms_;
  std::optional<SurveyAssociation> association_;  // with a survey only
  int association_changes_ = 0;                   // see SemanticSnapshot
  int association_withdrawals_ = 0;               // see SemanticSnapshot
  std::string last_withdrawal_;
  std::optional<GeoPositioner> geo_;              // with a survey only
  std::optional<Sim3d> object_map_fit_;           // GeoSource::kObjectMap's transform
  uint64_t next_batch_ = 0;
};

}  // namespace ptisim::slam
