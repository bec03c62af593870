#pragma once
// The report people look at after `ptisim run` (and `ptisim slam` with a
// ground truth): report.md with the headline numbers and PNG plots - top and
// side view of the estimated (aligned) and true trajectory with the tower's
// insulators and the mapped objects, ATE over time with the lighting events
// marked, object error per batch. Sweep and stress reports: the merged table
// with error and time against the window size N, or ATE per scenario.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slam/core/sequence.h"
#include "slam/core/transform.h"
#include "slam/eval/object_error.h"
#include "tools/ptisim/sweep.h"

namespace ptisim::tools {

// A frame's light, for marking lighting events on the ATE plot.
struct LightSample {
  double t_s = 0.0;
  double sun_luminance = 0.0;
  double cloud_coverage = 0.0;
  double sun_angle_deg = -1.0;  // optical axis to the sun; -1 unknown
};

struct RunPlotInputs {
  std::vector<slam::StampedPose> truth;     // camera, world (ENU)
  std::vector<slam::StampedPose> estimate;  // camera, SLAM frame
  std::optional<slam::Sim3d> truth_from_estimate;
  std::vector<slam::TruthObject> insulators;  // world (ENU)
  std::vector<Eigen::Vector3d> objects_slam;  // mapped objects, SLAM frame
  std::vector<LightSample> light;             // per frame, may be empty
};

// Instants where the light steps: the sun's luminance changes by more than
// 25 % within a second, or the cloud cover by more than 0.15; one event per
// two seconds at most.
std::vector<double> LightingEvents(const std::vector<LightSample>& light);

// Writes trajectory_top.png, trajectory_side.png, ate_over_time.png,
// object_error.png (with objects) and report.md into `dir`.
void WriteRunReport(const std::string& dir, const nlohmann::json& report,
                    const RunPlotInputs& inputs);

// Writes report.md and the sweep's plots (sweep_error.png and sweep_time.png
// over slam.semantic.window, or stress_ate.png) into `dir`.
void WriteSweepReport(const std::string& dir, const MergeInput& input,
                      const std::vector<CellSummary>& cells, const std::string& summary);

}  // namespace ptisim::tools
