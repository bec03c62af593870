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

#include "sim/lighting/lighting_record.h"
#include "slam/core/sequence.h"
#include "slam/core/transform.h"
#include "slam/eval/object_error.h"
#include "slam/pipeline/system.h"
#include "tools/ptisim/semantic_results.h"
#include "tools/ptisim/sweep.h"

namespace ptisim::tools {

struct RunPlotInputs {
  std::vector<slam::StampedPose> truth;     // camera, world (ENU)
  std::vector<slam::StampedPose> estimate;  // camera, SLAM frame
  std::optional<slam::Sim3d> truth_from_estimate;
  std::vector<slam::TruthObject> insulators;  // world (ENU)
  std::vector<Eigen::Vector3d> objects_slam;  // mapped objects, SLAM frame
  std::vector<sim::LightingRecord> light;     // per frame, may be empty
};

// The plot inputs of a finished run: the truth, the system's frame
// trajectory and mapped objects, and the light per frame.
RunPlotInputs PlotInputs(const slam::System& system, const SemanticTruth& truth,
                         std::vector<sim::LightingRecord> light);

// Writes trajectory_top.png, trajectory_side.png, ate_over_time.png,
// object_error.png (with objects) and report.md into `dir`.
void WriteRunReport(const std::string& dir, const nlohmann::json& report,
                    const RunPlotInputs& inputs);

// Writes report.md and the sweep's plots (sweep_error.png and sweep_time.png
// over slam.semantic.window, or stress_ate.png) into `dir`.
void WriteSweepReport(const std::string& dir, const MergeInput& input,
                      const std::vector<CellSummary>& cells, const std::string& summary);

}  // namespace ptisim::tools
