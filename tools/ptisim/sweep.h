#pragma once
// Sweeps of `ptisim run`: the cartesian product of axes (swept --set keys,
// lighting, plans, named scenarios) and seeds. Each point is one job, a
// self-contained `ptisim run` command line that writes its own folder, so the
// local worker pool, GNU parallel and a Slurm array run the very same
// commands, and merging reads back only what the jobs wrote.
//
// A sweep folder holds sweep.json (the jobs: name, cell, seed, command),
// jobs.txt (one command per line), runs/NAME/ (each job's `ptisim run`
// output, report.json among it) and logs/NAME.log; merging adds results.csv,
// summary.md and summary.json.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ptisim::tools {

// One value of an axis: its label in tables and the run options it adds.
struct AxisValue {
  std::string label;              // "6", "against_sun"
  std::vector<std::string> args;  // {"--set", "slam.semantic.window=6"}
};

struct SweepAxis {
  std::string name;  // "slam.semantic.window", "lighting", "scenario"
  std::vector<AxisValue> values;
};

// A comma list whose items are values or numeric ranges "lo..hi" or
// "lo..hi..step" (inclusive): "6,8,10..15..5" gives 6 8 10 15. InputError
// naming `option` on an empty item or a malformed range.
std::vector<std::string> ExpandList(const std::string& text, const std::string& option);

// `--set key=LIST`: the key swept over the list's values.
SweepAxis SetAxis(const std::string& text);
// `--lighting` and `--plan` lists: built-in names (scenes/lighting/NAME.yaml,
// flightplans/NAME.yaml) or files.
SweepAxis LightingAxis(const std::string& list);
SweepAxis PlanAxis(const std::string& list);
// `ptisim stress --scenarios`: the paper's Section 4.6 scenarios as plan and
// lighting pairs (normal, rapid_rotation, light_change, against_sun, flashes).
SweepAxis ScenarioAxis(const std::string& list);
// The most jobs one sweep may hold (a sweep folder of that many runs is
// already hundreds of GB).
inline constexpr size_t kMaxSweepJobs = 10000;

// `--seeds`: a count K (seeds 1..K, K <= kMaxSweepJobs) or a list with
// ranges ("3,7", "11..20").
std::vector<uint64_t> ParseSeeds(const std::string& text);

struct SweepJob {
  std::string name;  // job_0001
  std::string
      cell;  // the point without the seed: "slam.semantic.window=6 lighting=normal"
  std::vector<std::pair<std::string, std::string>> point;  // axis name, value label
  uint64_t seed = 1;
  std::vector<std::string> args;  // `ptisim run` options, --out excepted
};

// Every axis value combination times every seed, in that nesting (the seed
// innermost), each job's args the `fixed` ones, then its axes', then --seed.
// InputError beyond kMaxSweepJobs jobs.
std::vector<SweepJob> ExpandSweep(const std::vector<SweepAxis>& axes,
                                  const std::vector<uint64_t>& seeds,
                                  const std::vector<std::string>& fixed);

// `word` quoted for a POSIX shell (unchanged when it needs no quoting).
std::string ShellQuote(const std::string& word);
// The job's command: `PTISIM run ARGS --out SWEEP_DIR/runs/NAME`, with
// `sweep_dir` absolute so that the line runs from any folder.
std::string JobCommand(const std::string& ptisim, const SweepJob& job,
                       const std::string& sweep_dir);
// A Slurm array script running line $SLURM_ARRAY_TASK_ID of `jobs_file`.
std::string SlurmArrayScript(const std::string& jobs_file, size_t jobs,
                             const std::string& sweep_dir);

// sweep.json of a sweep folder.
nlohmann::json SweepManifest(const std::vector<SweepJob>& jobs,
                             const std::vector<std::string>& commands,
                             const std::string& kind);

// What a job left.
struct JobResult {
  std::string name, cell;
  std::vector<std::pair<std::string, std::string>> point;
  uint64_t seed = 1;
  std::string command;    // its command line (sweep.json), "" for a run folder
  nlohmann::json report;  // its report.json
};

// The number (a boolean as 0 or 1) at a dotted path of a report,
// "ate.sim3.rmse_m"; nullopt when absent or of another type.
std::optional<double> ReportNumber(const nlohmann::json& report, const std::string& path);

struct MergeInput {
  std::vector<JobResult> results;
  std::vector<std::string> problems;  // "job_0003: no report.json (not run or failed)"
  std::string kind = "sweep";         // "sweep", "stress" or "campaign"
};

// Reads the jobs of sweep folders (sweep.json) or single `ptisim run`
// folders (report.json; their cell from its configuration). A sweep's
// missing, corrupt or foreign (not a run report) job is listed in `problems`
// and the rest are merged; InputError when a folder is neither, when a run
// folder's report is not a run's, or when two folders overlap (the same
// runs would count twice).
MergeInput ReadResults(const std::vector<std::string>& dirs);

// One cell over its seeds.
struct CellSummary {
  std::string cell;
  std::vector<std::pair<std::string, std::string>> point;
  int runs = 0;
  int slam_success = 0;   // Section 4.6.1's rule
  double ate_rmse_m = 0;  // mean over the successful runs
  int all_mapped = 0;     // every visible insulator mapped, no duplicate or ghost
  int association_right = 0;
  int duplicates = 0, ghosts = 0;              // summed over the runs
  double object_rmse_m = -1, geo_rmse_m = -1;  // means, -1: none
  double geo_max_m = -1;                       // largest
  double batch_ms = -1, depth_ms = -1,
         positioning_ms = -1;  // medians of the runs' medians
  double points = -1;          // median points per batch, median over the runs
  double batch_period_s = -1;  // median time between batches, median over the runs
  std::vector<uint64_t> failed_seeds;  // SLAM failures
};

std::vector<CellSummary> SummarizeCells(const std::vector<JobResult>& results);

// The paper's rule (Section 4.5.1): the largest window whose batch time fits
// the keyframe period.
struct WindowTiming {
  int window = 0;
  double batch_ms = 0.0;           // median semantic batch
  double keyframe_period_s = 0.0;  // median time between batches
};
struct WindowRecommendation {
  bool found = false;
  int window = 0;
  std::string reason;  // the numbers that led to it
};
WindowRecommendation RecommendWindow(std::vector<WindowTiming> timings);

// Tables of the merged results: the Table 5 layout for sweeps (the paper's
// rows beside cells that sweep slam.semantic.window), the Table 7 layout for
// stress tests, and the window recommendation; markdown.
std::string FormatSummary(const MergeInput& input, const std::vector<CellSummary>& cells);
// One row per job.
std::string ResultsCsv(const std::vector<JobResult>& results);
nlohmann::json SummaryJson(const MergeInput& input,
                           const std::vector<CellSummary>& cells);

}  // namespace ptisim::tools
