#pragma once
// What `ptisim run` and `ptisim slam` write and print about the semantic half
// of PTI-SLAM: the object map, the per-batch observations, the semi-dense
// object clouds, the geo-positioned trajectory (ENU and WGS84), and - with a
// ground truth - object and geo-positioning errors in the layouts of the
// paper's Tables 3, 4, 8 and 9, beside its figures.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>
#include "slam/semantic/grid_roi.h"

#include "slam/core/sequence.h"
#include "slam/eval/object_error.h"
#include "slam/geo/survey.h"
#include "slam/pipeline/system.h"

namespace ptisim::tools {

// What evaluation knows and the SLAM does not.
struct SemanticTruth {
  std::vector<slam::TruthObject> insulators;   // all of the scene's, world (ENU) frame
  std::set<int> visible;                       // instances the flight shows (see cmd_run)
  std::vector<slam::StampedPose> poses;        // camera ground truth, world (ENU)
  std::optional<slam::Sim3d> truth_from_slam;  // the ATE's Sim(3) alignment
};

// Counts, per insulator, the frames that show it whole and large enough to be
// positioned: its box does not touch the image border and its pixels fall in
// at least `roi.min_cells` cells of the semantic RoI grid (the pipeline's own
// floor: a smaller RoI is dropped before depth estimation). That floor scales
// with the image as the grid does, and it counts a full-size tower's strings
// seen from 10 m, which a fixed share of the image (0.1 % before) did not.
// The objects a flight "sees", which the object map should hold once each.
class InsulatorVisibility {
 public:
  InsulatorVisibility(const std::vector<slam::TruthObject>& insulators,
                      const slam::GridRoiOptions& roi);
  // Adds a frame's instance layer (CV_16UC1).
  void Add(const cv::Mat& instance);
  // Instances shown in at least `min_frames` frames.
  std::set<int> Visible(int min_frames) const;

 private:
  std::vector<int> slot_;    // instance id -> index in frames_, -1 for others
  std::vector<int> ids_;     // index -> instance id
  std::vector<int> frames_;  // index -> frames that showed it
  slam::GridRoiOptions roi_;
};

// The semantic part of the report (see WriteSemanticResults), without files.
nlohmann::json SemanticReport(const slam::System& system,
                              const std::optional<slam::Survey>& survey,
                              const SemanticTruth* truth);

// Writes objects.csv, batches.csv, objects.ply, geo_trajectory.txt and
// geo_wgs84.csv into `dir` and adds "objects", "geo" and semantic timings to
// `report`. `survey` as handed to the SLAM (for WGS84), `truth` may be null.
void WriteSemanticResults(const slam::System& system, const std::string& dir,
                          const std::optional<slam::Survey>& survey,
                          const SemanticTruth* truth, nlohmann::json* report);

// The semantic tables of `report` beside the paper's (empty without them).
std::string FormatSemanticTables(const nlohmann::json& report);

}  // namespace ptisim::tools
