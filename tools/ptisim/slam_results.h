#pragma once
// What `ptisim slam` and `ptisim run` write and print after a SLAM run:
// trajectories (TUM), tracking states, map points (PLY), report.json with
// accuracy (when a ground truth is at hand), tracking, loops and timings, and
// the Table 2 comparison with the paper.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slam/core/gnss.h"
#include "slam/core/sequence.h"
#include "slam/pipeline/system.h"

namespace ptisim::tools {

// Timings in ms as report.json holds them: count, median, mean, min, max, sd.
nlohmann::json TimingJson(const std::vector<double>& ms);

// Writes the results of a finished `system` into folder `dir` and returns the
// report (also written as report.json). `truth` may be empty (no evaluation).
// The evaluation is tools' business: slam/ never sees the truth.
nlohmann::json WriteSlamResults(const slam::System& system, const std::string& dir,
                                const std::vector<slam::StampedPose>& truth,
                                nlohmann::json configuration);

// The receiver's fixes (gnss.csv) as positions of the camera, the antenna's
// `lever_arm` (ENU, from the camera) taken off, scored against the truth as
// the paper's Table 2 scores its airborne GPS: raw, and with the first fix
// moved onto the truth (GPS-alignment). Returns report.json's `gnss` object
// (`fixes`, `gps`, `gps_alignment`) and sets `table` to the printed rows.
nlohmann::json ScoreGnss(const std::vector<slam::GnssFix>& fixes,
                         const Eigen::Vector3d& lever_arm,
                         const std::vector<slam::StampedPose>& truth, std::string* table);

// Prints the run summary and, with a truth, the ATE table beside the paper's.
void PrintSlamSummary(const nlohmann::json& report, const std::string& ate_table);

// Loads the shipped vocabulary (assets/vocabulary/orb_vocabulary.bin) or `path`.
std::shared_ptr<const slam::Vocabulary> LoadVocabulary(const std::string& path);

}  // namespace ptisim::tools
