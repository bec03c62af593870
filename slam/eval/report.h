#pragma once
// Human- and machine-readable reports of trajectory metrics: the Table 2
// layout with the paper's rows beside ours, and JSON for report.json.

#include <string>

#include <nlohmann/json.hpp>

#include "slam/eval/success_rule.h"
#include "slam/eval/trajectory_error.h"

namespace ptisim::slam {

// The ATE in the layout of the paper's Table 2 (rows x, y, z, resultant;
// columns RMSE, mean, median, max, min, S.D., metres), our rows first,
// then the paper's PTI-SLAM and GPS-alignment rows, labelled. A failed
// result gives one line saying why.
std::string FormatAteTable(const AteResult& ate);
// Table 2's GPS rows: the simulated receiver's error against the truth, raw
// ("GPS", no alignment) and with its first fix moved onto the truth
// ("GPS-alignment", the paper's method), x, y, z and resultant each, beside
// the paper's GPS and GPS-alignment rows.
std::string FormatGnssAteTable(const AteResult& gps, const AteResult& gps_alignment);
// The RPE as two rows (translation m, rotation deg) with the same columns.
std::string FormatRpeTable(const RpeResult& rpe);

// {"rmse_<unit>", "mean_<unit>", "median_<unit>", "max_<unit>", "min_<unit>",
// "sd_<unit>", "count"}; unit "m" by default ("deg", "ms" for others).
nlohmann::json ToJson(const ErrorStats& stats, const std::string& unit = "m");
// Resultant statistics at the top level (rmse_m ...), plus "x", "y", "z",
// "matched", "scale", "alignment", "truth_from_estimate"; a failed result has
// "alignment", "matched" and "failure" only.
nlohmann::json ToJson(const AteResult& ate);
// {"alignment", "scale", "delta_s", "pairs", "translation": {.._m},
// "rotation": {.._deg}}, or "failure" instead of the statistics.
nlohmann::json ToJson(const RpeResult& rpe);
// {"success", "reason", "ate_threshold_m", "scene_scale_m", "lost_tail_s"}.
nlohmann::json ToJson(const RunVerdict& verdict);

}  // namespace ptisim::slam
