#include "tools/ptisim/sweep.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include "slam/core/error.h"
#include "slam/core/text_file.h"
#include "slam/eval/paper_reference.h"
#include "slam/eval/trajectory_error.h"
#include "tools/ptisim/campaign.h"
#include "tools/ptisim/lighting_analysis.h"

namespace ptisim::tools {
namespace fs = std::filesystem;
namespace {

// A number of a range, or InputError naming `option`.
double RangeNumber(const std::string& text, const std::string& item,
                   const std::string& option) {
  size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw slam::InputError(slam::InputLocation{option, 0, 0, ""},
                           "range '" + item + "': '" + text + "' is not a number");
  }
  return value;
}

// "%g" without trailing noise: 10, 0.5, 1e-05.
std::string NumberText(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

std::vector<std::string> SplitOn(const std::string& text, const std::string& separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at - start));
    if (at == std::string::npos) return parts;
    start = at + separator.size();
  }
}

// A built-in name (no '/' and no extension) as the file `folder/NAME.yaml`;
// a file that exists as given becomes absolute, so job lines run anywhere.
std::string DataFile(const std::string& name, const std::string& folder) {
  if (fs::exists(name)) return fs::absolute(name).string();
  if (name.find('/') == std::string::npos && name.find('.') == std::string::npos)
    return folder + "/" + name + ".yaml";
  return name;
}

SweepAxis FileAxis(const std::string& name, const std::string& option,
                   const std::string& list, const std::string& folder) {
  SweepAxis axis{name, {}};
  for (const std::string& item : ExpandList(list, option)) {
    const std::string stem = fs::path(item).stem().string();
    axis.values.push_back({stem, {option, DataFile(item, folder)}});
  }
  return axis;
}

// Median and mean of `values` (slam::Summarize), -1 when there are none.
double Median(const std::vector<double>& values) {
  return values.empty() ? -1.0 : slam::Summarize(values).median;
}

double Mean(const std::vector<double>& values) {
  return values.empty() ? -1.0 : slam::Summarize(values).mean;
}

std::string Fixed(double value, int digits, double scale = 1.0) {
  if (value < 0.0) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value * scale);
  return buffer;
}

std::string Ratio(int k, int n) { return std::to_string(k) + "/" + std::to_string(n); }

// A run folder's cell when it was not part of a sweep: its configuration.
JobResult RunFolderResult(const std::string& dir, nlohmann::json report) {
  JobResult r;
  r.name = fs::path(dir).filename().string();
  const nlohmann::json c = report.value("configuration", nlohmann::json::object());
  r.seed = c.value("seed", uint64_t{1});
  r.point.push_back({"plan", fs::path(c.value("plan", std::string())).stem().string()});
  r.point.push_back(
      {"lighting", fs::path(c.value("lighting", std::string())).stem().string()});
  for (const nlohmann::json& s : c.value("set", nlohmann::json::array())) {
    const std::string text = s.get<std::string>();
    const size_t eq = text.find('=');
    r.point.push_back(
        {text.substr(0, eq), eq == std::string::npos ? "" : text.substr(eq + 1)});
  }
  for (const auto& [axis, value] : r.point) {
    if (!r.cell.empty()) r.cell += " ";
    r.cell += axis + "=" + value;
  }
  r.report = std::move(report);
  return r;
}

// What is wrong with a parsed report.json, or "" when it is a run's report
// (an object with the run's configuration and tracking counts).
std::string ReportFault(const nlohmann::json& report) {
  if (!report.is_object()) return "not a JSON object";
  if (!report.contains("configuration") || !report["configuration"].is_object())
    return "no configuration object";
  // The fields RunFolderResult reads, of the types it reads them as.
  const nlohmann::json& c = report["configuration"];
  if (c.contains("seed") && !c["seed"].is_number_unsigned())
    return "configuration.seed is not a whole number";
  for (const char* key : {"plan", "lighting"}) {
    if (c.contains(key) && !c[key].is_string())
      return std::string("configuration.") + key + " is not text";
  }
  if (c.contains("set") &&
      (!c["set"].is_array() ||
       !std::all_of(c["set"].begin(), c["set"].end(),
                    [](const nlohmann::json& s) { return s.is_string(); })))
    return "configuration.set is not a list of KEY=VALUE texts";
  if (!report.contains("tracking") || !report["tracking"].is_object() ||
      !report["tracking"].contains("frames") ||
      !report["tracking"]["frames"].is_number_integer())
    return "no tracking.frames count";
  return "";
}

// report.json of `dir`, or a problem.
std::optional<nlohmann::json> ReadReport(const std::string& dir, const std::string& name,
                                         std::vector<std::string>* problems) {
  const std::string path = dir + "/report.json";
  if (!fs::exists(path)) {
    problems->push_back(name + ": no report.json (not run, still running or failed)");
    return std::nullopt;
  }
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(slam::ReadTextFile(path));
  } catch (const std::exception& e) {
    problems->push_back(name + ": corrupt " + path + ": " + e.what());
    return std::nullopt;
  }
  const std::string fault = ReportFault(report);
  if (!fault.empty()) {
    problems->push_back(name + ": " + path + " is not a ptisim run report (" + fault +
                        ")");
    return std::nullopt;
  }
  return report;
}

// Throws when two of `dirs` are the same folder, or one holds another (a
// run folder inside a sweep also given): its runs would count twice.
void RejectOverlappingFolders(const std::vector<std::string>& dirs) {
  std::vector<fs::path> seen;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(dir), ec);
    if (p.filename().empty()) p = p.parent_path();  // a trailing separator
    for (size_t i = 0; i < seen.size(); ++i) {
      const auto [a, b] =
          std::mismatch(p.begin(), p.end(), seen[i].begin(), seen[i].end());
      if (a == p.end() || b == seen[i].end()) {
        throw slam::InputError(slam::InputLocation{dir, 0, 0, ""},
                               "the same runs as " + dirs[i] +
                                   " (one folder holds the other, or both are one); "
                                   "name each folder once");
      }
    }
    seen.push_back(p);
  }
}

}  // namespace

std::optional<double> ReportNumber(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* node = &j;
  for (const std::string& key : SplitOn(path, ".")) {
    if (!node->is_object() || !node->contains(key)) return std::nullopt;
    node = &(*node)[key];
  }
  if (node->is_number()) return node->get<double>();
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  return std::nullopt;
}

std::vector<std::string> ExpandList(const std::string& text, const std::string& option) {
  std::vector<std::string> values;
  for (const std::string& item : SplitOn(text, ",")) {
    if (item.empty()) {
      throw slam::InputError(slam::InputLocation{option, 0, 0, ""},
                             "empty value in the list '" + text + "'");
    }
    if (item.find("..") == std::string::npos) {
      values.push_back(item);
      continue;
    }
    const std::vector<std::string> bounds = SplitOn(item, "..");
    if (bounds.size() > 3) {
      throw slam::InputError(slam::InputLocation{option, 0, 0, ""},
                             "range '" + item + "': expected lo..hi or lo..hi..step");
    }
    const double lo = RangeNumber(bounds[0], item, option);
    const double hi = RangeNumber(bounds[1], item, option);
    const double step = bounds.size() == 3 ? RangeNumber(bounds[2], item, option) : 1.0;
    if (step <= 0.0 || hi < lo || (hi - lo) / step > 10000) {
      throw slam::InputError(slam::InputLocation{option, 0, 0, ""},
                             "range '" + item + "': needs lo <= hi and a step > 0 " +
                                 "giving at most 10000 values");
    }
    // Counted, not accumulated, so 0..1..0.1 ends at 1 exactly.
    const int count = static_cast<int>(std::floor((hi - lo) / step + 1e-9)) + 1;
    for (int i = 0; i < count; ++i) values.push_back(NumberText(lo + i * step));
  }
  return values;
}

SweepAxis SetAxis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw slam::InputError(slam::InputLocation{"--set", 0, 0, ""},
                           "expected key=value or key=v1,v2,... got '" + text + "'");
  }
  SweepAxis axis{text.substr(0, eq), {}};
  for (const std::string& v : ExpandList(text.substr(eq + 1), "--set " + axis.name))
    axis.values.push_back({v, {"--set", axis.name + "=" + v}});
  return axis;
}

SweepAxis LightingAxis(const std::string& list) {
  return FileAxis("lighting", "--lighting", list, "scenes/lighting");
}

SweepAxis PlanAxis(const std::string& list) {
  return FileAxis("plan", "--plan", list, "flightplans");
}

SweepAxis ScenarioAxis(const std::string& list) {
  // Section 4.6: the circumvolant flight under normal light, with rapid
  // rotations, under changing light; plus our against-the-sun and flash cases.
  const std::map<std::string, std::pair<std::string, std::string>> known = {
      {"normal", {"circumvolant", "normal"}},
      {"rapid_rotation", {"rapid_rotation", "normal"}},
      {"light_change", {"circumvolant", "light_change"}},
      {"against_sun", {"handheld_against_sun", "against_sun"}},
      {"flashes", {"circumvolant", "flashes"}},
  };
  SweepAxis axis{"scenario", {}};
  for (const std::string& name : ExpandList(list, "--scenarios")) {
    const auto it = known.find(name);
    if (it == known.end()) {
      throw slam::InputError(slam::InputLocation{"--scenarios", 0, 0, ""},
                             "unknown scenario '" + name +
                                 "' (expected normal, rapid_rotation, light_change, "
                                 "against_sun or flashes)");
    }
    axis.values.push_back(
        {name,
         {"--plan", "flightplans/" + it->second.first + ".yaml", "--lighting",
          "scenes/lighting/" + it->second.second + ".yaml"}});
  }
  return axis;
}

std::vector<uint64_t> ParseSeeds(const std::string& text) {
  const std::vector<std::string> items = ExpandList(text, "--seeds");
  const bool count = items.size() == 1 && text.find("..") == std::string::npos;
  std::vector<uint64_t> seeds;
  for (const std::string& item : items) {
    size_t used = 0;
    long long value = -1;
    try {
      value = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || value < (count ? 1 : 0) ||
        (count && value > static_cast<long long>(kMaxSweepJobs))) {
      throw slam::InputError(slam::InputLocation{"--seeds", 0, 0, ""},
                             "expected a count K in [1, " +
                                 std::to_string(kMaxSweepJobs) +
                                 "] or a list of seeds >= 0, got '" + text + "'");
    }
    seeds.push_back(static_cast<uint64_t>(value));
  }
  if (count) {
    const uint64_t k = seeds.front();
    seeds.clear();
    for (uint64_t s = 1; s <= k; ++s) seeds.push_back(s);
  }
  return seeds;
}

std::vector<SweepJob> ExpandSweep(const std::vector<SweepAxis>& axes,
                                  const std::vector<uint64_t>& seeds,
                                  const std::vector<std::string>& fixed) {
  // Counted before anything is expanded: a mistyped count must not exhaust memory.
  double count = static_cast<double>(seeds.size());
  for (const SweepAxis& axis : axes) count *= static_cast<double>(axis.values.size());
  if (count > kMaxSweepJobs) {
    throw slam::InputError(slam::InputLocation{"--seeds", 0, 0, ""},
                           "the sweep would have " + NumberText(count) +
                               " jobs; at most " + std::to_string(kMaxSweepJobs) +
                               " (fewer seeds or values)");
  }
  std::vector<SweepJob> points(1);
  for (const SweepAxis& axis : axes) {
    std::vector<SweepJob> next;
    for (const SweepJob& p : points) {
      for (const AxisValue& v : axis.values) {
        SweepJob q = p;
        q.point.push_back({axis.name, v.label});
        q.args.insert(q.args.end(), v.args.begin(), v.args.end());
        next.push_back(std::move(q));
      }
    }
    points = std::move(next);
  }
  std::vector<SweepJob> jobs;
  for (const SweepJob& p : points) {
    std::string cell;
    for (const auto& [axis, value] : p.point)
      cell += (cell.empty() ? "" : " ") + axis + "=" + value;
    for (uint64_t seed : seeds) {
      SweepJob job = p;
      char name[32];
      std::snprintf(name, sizeof(name), "job_%04zu", jobs.size() + 1);
      job.name = name;
      job.cell = cell.empty() ? "all" : cell;
      job.seed = seed;
      job.args = fixed;
      job.args.insert(job.args.end(), p.args.begin(), p.args.end());
      job.args.push_back("--seed");
      job.args.push_back(std::to_string(seed));
      jobs.push_back(std::move(job));
    }
  }
  return jobs;
}

std::string ShellQuote(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string("-_./=:,+@%").find(c) != std::string::npos;
  });
  if (plain) return word;
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string JobCommand(const std::string& ptisim, const SweepJob& job,
                       const std::string& sweep_dir) {
  std::string line = ShellQuote(ptisim) + " run";
  for (const std::string& a : job.args) line += " " + ShellQuote(a);
  line += " --out " + ShellQuote(sweep_dir + "/runs/" + job.name);
  line += " > " + ShellQuote(sweep_dir + "/logs/" + job.name + ".log") + " 2>&1";
  return line;
}

std::string SlurmArrayScript(const std::string& jobs_file, size_t jobs,
                             const std::string& sweep_dir) {
  return "#!/bin/bash\n"
         "# Slurm array of a ptisim sweep: task i runs line i of the jobs file.\n"
         "# Submit: sbatch " +
         ShellQuote(jobs_file + ".sbatch") + "; then: ptisim merge " +
         ShellQuote(sweep_dir) +
         "\n"
         "#SBATCH --job-name=ptisim-sweep\n"
         "#SBATCH --array=1-" +
         std::to_string(jobs) +
         "\n"
         "#SBATCH --cpus-per-task=2\n"
         "#SBATCH --output=" +
         sweep_dir +
         "/logs/slurm_%a.out\n"
         "set -euo pipefail\n"
         "line=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" " +
         ShellQuote(jobs_file) +
         ")\n"
         "exec bash -c \"$line\"\n";
}

nlohmann::json SweepManifest(const std::vector<SweepJob>& jobs,
                             const std::vector<std::string>& commands,
                             const std::string& kind) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t i = 0; i < jobs.size(); ++i) {
    nlohmann::json point = nlohmann::json::array();
    for (const auto& [axis, value] : jobs[i].point) point.push_back({axis, value});
    list.push_back({{"name", jobs[i].name},
                    {"cell", jobs[i].cell},
                    {"point", point},
                    {"seed", jobs[i].seed},
                    {"command", commands[i]}});
  }
  return {{"kind", kind}, {"jobs", list}};
}

MergeInput ReadResults(const std::vector<std::string>& dirs) {
  RejectOverlappingFolders(dirs);
  MergeInput input;
  std::set<std::string> kinds;
  for (const std::string& dir : dirs) {
    const std::string manifest_path = dir + "/sweep.json";
    if (fs::exists(manifest_path)) {
      nlohmann::json manifest;
      try {
        manifest = nlohmann::json::parse(slam::ReadTextFile(manifest_path));
      } catch (const nlohmann::json::exception& e) {
        throw slam::InputError(slam::InputLocation{manifest_path, 0, 0, ""},
                               std::string("not a sweep manifest: ") + e.what());
      }
      if (!manifest.contains("jobs") || !manifest["jobs"].is_array()) {
        throw slam::InputError(slam::InputLocation{manifest_path, 0, 0, "jobs"},
                               "missing the list of jobs");
      }
      kinds.insert(manifest.value("kind", std::string("sweep")));
      for (const nlohmann::json& j : manifest["jobs"]) {
        JobResult r;
        try {
          r.name = j.at("name").get<std::string>();
          r.cell = j.at("cell").get<std::string>();
          r.seed = j.at("seed").get<uint64_t>();
          r.command = j.value("command", std::string());
          for (const nlohmann::json& p : j.at("point"))
            r.point.push_back({p.at(0).get<std::string>(), p.at(1).get<std::string>()});
        } catch (const nlohmann::json::exception& e) {
          throw slam::InputError(slam::InputLocation{manifest_path, 0, 0, "jobs"},
                                 std::string("malformed job entry: ") + e.what());
        }
        std::optional<nlohmann::json> report =
            ReadReport(dir + "/runs/" + r.name, dir + ": " + r.name, &input.problems);
        if (!report) continue;
        r.report = std::move(*report);
        input.results.push_back(std::move(r));
      }
    } else if (fs::exists(dir + "/report.json")) {
      // A run folder named on the command line must hold a run's report.
      std::vector<std::string> problems;
      std::optional<nlohmann::json> report = ReadReport(dir, dir, &problems);
      if (!report) throw slam::InputError(problems.front());
      input.results.push_back(RunFolderResult(dir, std::move(*report)));
    } else {
      throw slam::InputError(slam::InputLocation{dir, 0, 0, ""},
                             "neither a sweep folder (sweep.json) nor a run folder "
                             "(report.json)");
    }
  }
  if (kinds.size() == 1) input.kind = *kinds.begin();
  return input;
}

std::vector<CellSummary> SummarizeCells(const std::vector<JobResult>& results) {
  std::vector<CellSummary> cells;
  std::map<std::string, size_t> index;
  std::map<std::string, std::vector<const JobResult*>> members;
  for (const JobResult& r : results) {
    if (!index.count(r.cell)) {
      index[r.cell] = cells.size();
      cells.push_back({});
      cells.back().cell = r.cell;
      cells.back().point = r.point;
    }
    members[r.cell].push_back(&r);
  }
  for (CellSummary& c : cells) {
    std::vector<double> ate, object, geo, batch, depth, positioning, points, period;
    for (const JobResult* r : members[c.cell]) {
      const nlohmann::json& j = r->report;
      ++c.runs;
      if (ReportNumber(j, "success.success").value_or(0.0) > 0.5) {
        ++c.slam_success;
        if (auto v = ReportNumber(j, "ate.sim3.rmse_m")) ate.push_back(*v);
      } else {
        c.failed_seeds.push_back(r->seed);
      }
      const auto visible = ReportNumber(j, "objects.truth_visible");
      const auto mapped = ReportNumber(j, "objects.mapped_visible");
      const int dups =
          static_cast<int>(ReportNumber(j, "objects.duplicates").value_or(0));
      const int ghosts = static_cast<int>(ReportNumber(j, "objects.ghosts").value_or(0));
      c.duplicates += dups;
      c.ghosts += ghosts;
      if (visible && mapped && *mapped >= *visible && dups == 0 && ghosts == 0)
        ++c.all_mapped;
      if (ReportNumber(j, "geo.association_correct").value_or(0.0) > 0.5)
        ++c.association_right;
      if (auto v = ReportNumber(j, "objects.rmse_m")) object.push_back(*v);
      if (auto v = ReportNumber(j, "geo.rmse_m")) {
        geo.push_back(*v);
        c.geo_max_m = std::max(c.geo_max_m, ReportNumber(j, "geo.max_m").value_or(*v));
      }
      if (auto v = ReportNumber(j, "timing.semantic_batch_ms.median"))
        batch.push_back(*v);
      if (auto v = ReportNumber(j, "timing.depth_ms.median")) depth.push_back(*v);
      if (auto v = ReportNumber(j, "timing.positioning_ms.median"))
        positioning.push_back(*v);
      if (auto v = ReportNumber(j, "objects.points_per_batch.median_points"))
        points.push_back(*v);
      if (auto v = ReportNumber(j, "objects.batch_period_s")) period.push_back(*v);
    }
    c.ate_rmse_m = Mean(ate);
    c.object_rmse_m = Mean(object);
    c.geo_rmse_m = Mean(geo);
    c.batch_ms = Median(batch);
    c.depth_ms = Median(depth);
    c.positioning_ms = Median(positioning);
    c.points = Median(points);
    c.batch_period_s = Median(period);
  }
  return cells;
}

WindowRecommendation RecommendWindow(std::vector<WindowTiming> timings) {
  std::sort(
      timings.begin(), timings.end(),
      [](const WindowTiming& a, const WindowTiming& b) { return a.window < b.window; });
  WindowRecommendation best;
  std::string numbers;
  for (const WindowTiming& t : timings) {
    const bool fits = t.batch_ms <= 1000.0 * t.keyframe_period_s;
    char line[160];
    std::snprintf(line, sizeof(line),
                  "N = %d: batch %.1f ms %s keyframe period %.0f ms; ", t.window,
                  t.batch_ms, fits ? "<=" : ">", 1000.0 * t.keyframe_period_s);
    numbers += line;
    if (fits) {
      best.found = true;
      best.window = t.window;
    }
  }
  if (!numbers.empty()) numbers.resize(numbers.size() - 2);
  best.reason = best.found
                    ? "N = " + std::to_string(best.window) +
                          " is the largest window whose batch fits the keyframe "
                          "period (" +
                          numbers + ")"
                    : "no window's batch fits the keyframe period (" + numbers + ")";
  return best;
}

namespace {

// The value of `axis` in a cell's point, "" if it is not swept.
std::string PointValue(const CellSummary& c, const std::string& axis) {
  for (const auto& [name, value] : c.point)
    if (name == axis) return value;
  return "";
}

constexpr const char* kWindowKey = "slam.semantic.window";

// Table 5's row for this cell, if the cell sweeps the window under a
// lighting the paper has ("normal"; "extreme" for against_sun).
std::string PaperTable5(const CellSummary& c) {
  const std::string window = PointValue(c, kWindowKey);
  if (window.empty()) return "";
  std::string lighting = PointValue(c, "lighting");
  if (lighting.empty()) lighting = "normal";
  const std::string scene = lighting == "against_sun" ? "extreme" : lighting;
  for (const slam::paper::WindowRow& p : slam::paper::kTable5) {
    if (scene == p.scene && std::to_string(p.window) == window) {
      if (p.error_m < 0) return "failed; " + Fixed(p.total_ms, 0) + " ms";
      return Fixed(p.error_m, 3) + " m, " + Fixed(p.total_ms, 0) + " / " +
             Fixed(p.depth_ms, 0) + " / " + Fixed(p.positioning_ms, 0) + " ms, " +
             std::to_string(p.points) + " pts";
    }
  }
  return "";
}

// Table 7's PTI-SLAM cell for a scenario.
std::string PaperTable7(const std::string& scenario) {
  std::string scene = scenario;
  std::replace(scene.begin(), scene.end(), '_', ' ');
  for (const slam::paper::RobustnessRow& p : slam::paper::kTable7) {
    if (std::string(p.method) == "PTI-SLAM" && scene == p.scene)
      return Ratio(p.successes, p.runs) + ", " + Fixed(p.ate_rmse_m, 4) + " m";
  }
  return "-";
}

// A failed run's verdict (report.json's success, its success false), or
// nullptr for a success or a report without a well-formed verdict.
const nlohmann::json* FailedVerdict(const JobResult& r) {
  if (!r.report.is_object() || !r.report.contains("success")) return nullptr;
  const nlohmann::json& success = r.report["success"];
  const bool failed = success.is_object() && success.contains("success") &&
                      success["success"].is_boolean() && !success["success"].get<bool>();
  return failed ? &success : nullptr;
}

// A string field of `j`, or `otherwise` when absent or not a string.
std::string Text(const nlohmann::json& j, const char* key, const char* otherwise) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : otherwise;
}

// The failed runs, each with its verdict and the light before the failure
// (ptisim run's success.light, from its lighting.csv records).
std::string FailureList(const std::vector<JobResult>& results) {
  std::string text;
  for (const JobResult& r : results) {
    const nlohmann::json* success = FailedVerdict(r);
    if (success == nullptr) continue;
    const nlohmann::json& light = success->value("light", nlohmann::json());
    text += "- " + r.cell + " seed " + std::to_string(r.seed) + ": " +
            Text(*success, "reason", "failed") + "; " +
            (light.is_object()                  ? FailureLightSummary(light)
             : success->contains("failure_t_s") ? std::string("no lighting record")
                                                : std::string("failure not dated")) +
            "\n";
  }
  if (text.empty()) return "";
  return "\nfailed runs, with the light in the 2 s before each failure (sun angle to the "
         "optical axis, saturated and glint fractions, light steps):\n" +
         text;
}

}  // namespace

std::string FormatSummary(const MergeInput& input,
                          const std::vector<CellSummary>& cells) {
  std::string text;
  if (input.kind == "campaign") {
    text += FormatCampaign(input);
  } else if (input.kind == "stress") {
    text +=
        "Table 7 layout (success by the Section 4.6.1 rule: not lost without "
        "recovery, ATE RMSE within the scene-scaled limit; ATE mean over the "
        "successes)\n\n";
    text +=
        "| scenario | runs | success | ATE RMSE m | failed seeds | paper PTI-SLAM |\n";
    text += "|---|---|---|---|---|---|\n";
    for (const CellSummary& c : cells) {
      std::string failed;
      for (uint64_t s : c.failed_seeds)
        failed += (failed.empty() ? "" : " ") + std::to_string(s);
      const std::string scenario = PointValue(c, "scenario");
      text += "| " + c.cell + " | " + std::to_string(c.runs) + " | " +
              Ratio(c.slam_success, c.runs) + " | " + Fixed(c.ate_rmse_m, 4) + " | " +
              (failed.empty() ? "-" : failed) + " | " + PaperTable7(scenario) + " |\n";
    }
  } else {
    text +=
        "Table 5 layout (per cell over its seeds: object error and geo error are "
        "means, times and points medians)\n\n";
    text +=
        "| cell | runs | SLAM ok | ATE cm | all mapped once | dup / ghost | object "
        "RMSE cm | association right | geo RMSE cm | geo max cm | batch total / depth "
        "/ positioning ms | points | batch period s | paper |\n";
    text += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const CellSummary& c : cells) {
      const std::string paper = PaperTable5(c);
      text += "| " + c.cell + " | " + std::to_string(c.runs) + " | " +
              Ratio(c.slam_success, c.runs) + " | " + Fixed(c.ate_rmse_m, 2, 100) +
              " | " + Ratio(c.all_mapped, c.runs) + " | " + std::to_string(c.duplicates) +
              " / " + std::to_string(c.ghosts) + " | " + Fixed(c.object_rmse_m, 2, 100) +
              " | " + Ratio(c.association_right, c.runs) + " | " +
              Fixed(c.geo_rmse_m, 2, 100) + " | " + Fixed(c.geo_max_m, 2, 100) + " | " +
              Fixed(c.batch_ms, 1) + " / " + Fixed(c.depth_ms, 1) + " / " +
              Fixed(c.positioning_ms, 1) + " | " + Fixed(c.points, 0) + " | " +
              Fixed(c.batch_period_s, 2) + " | " + (paper.empty() ? "-" : paper) + " |\n";
    }
    // The window recommendation, per value of the other axes.
    std::map<std::string, std::vector<WindowTiming>> by_rest;
    for (const CellSummary& c : cells) {
      const std::string window = PointValue(c, kWindowKey);
      if (window.empty() || c.batch_ms < 0 || c.batch_period_s < 0) continue;
      std::string rest;
      for (const auto& [axis, value] : c.point)
        if (axis != kWindowKey) rest += (rest.empty() ? "" : " ") + axis + "=" + value;
      by_rest[rest].push_back({std::atoi(window.c_str()), c.batch_ms, c.batch_period_s});
    }
    for (const auto& [rest, timings] : by_rest) {
      const WindowRecommendation r = RecommendWindow(timings);
      text += "\nrecommended window" + (rest.empty() ? "" : " for " + rest) + ": " +
              (r.found ? "N = " + std::to_string(r.window) : "none") + ". " + r.reason +
              "\n";
    }
  }
  text += FailureList(input.results);
  if (!input.problems.empty()) {
    text += "\nnot merged (" + std::to_string(input.problems.size()) + "):\n";
    for (const std::string& p : input.problems) text += "- " + p + "\n";
  }
  return text;
}

std::string ResultsCsv(const std::vector<JobResult>& results) {
  const std::vector<std::pair<std::string, std::string>> columns = {
      {"success", "success.success"},
      {"ate_rmse_m", "ate.sim3.rmse_m"},
      {"lost_frames", "tracking.lost_frames"},
      {"relocalisations", "tracking.relocalisations"},
      {"loops", "loops.closed"},
      {"objects", "objects.count"},
      {"truth_visible", "objects.truth_visible"},
      {"mapped_visible", "objects.mapped_visible"},
      {"duplicates", "objects.duplicates"},
      {"ghosts", "objects.ghosts"},
      {"object_rmse_m", "objects.rmse_m"},
      {"association_correct", "geo.association_correct"},
      {"geo_rmse_m", "geo.rmse_m"},
      {"geo_max_m", "geo.max_m"},
      {"batch_ms", "timing.semantic_batch_ms.median"},
      {"depth_ms", "timing.depth_ms.median"},
      {"positioning_ms", "timing.positioning_ms.median"},
      {"points", "objects.points_per_batch.median_points"},
      {"batch_period_s", "objects.batch_period_s"},
      {"track_ms", "timing.track_ms.median"},
      {"wall_s", "timing.wall_s"},
      {"coverage", "tracking.coverage"},
      {"init_t_s", "tracking.init_t_s"},
      {"resets", "tracking.resets"},
  };
  std::string text = "job,cell,seed";
  for (const auto& [name, path] : columns) text += "," + name;
  text += "\n";
  for (const JobResult& r : results) {
    text += r.name + ",\"" + r.cell + "\"," + std::to_string(r.seed);
    for (const auto& [name, path] : columns) {
      const std::optional<double> v = ReportNumber(r.report, path);
      text += "," + (v ? NumberText(*v) : std::string());
    }
    text += "\n";
  }
  return text;
}

nlohmann::json SummaryJson(const MergeInput& input,
                           const std::vector<CellSummary>& cells) {
  // -1 marks "none measured" in CellSummary; null in JSON.
  const auto value = [](double v) {
    return v < 0 ? nlohmann::json() : nlohmann::json(v);
  };
  nlohmann::json list = nlohmann::json::array();
  for (const CellSummary& c : cells) {
    nlohmann::json point = nlohmann::json::object();
    for (const auto& [axis, value] : c.point) point[axis] = value;
    list.push_back({{"cell", c.cell},
                    {"point", point},
                    {"runs", c.runs},
                    {"slam_success", c.slam_success},
                    {"failed_seeds", c.failed_seeds},
                    {"ate_rmse_m", value(c.ate_rmse_m)},
                    {"all_mapped", c.all_mapped},
                    {"duplicates", c.duplicates},
                    {"ghosts", c.ghosts},
                    {"association_right", c.association_right},
                    {"object_rmse_m", value(c.object_rmse_m)},
                    {"geo_rmse_m", value(c.geo_rmse_m)},
                    {"geo_max_m", value(c.geo_max_m)},
                    {"batch_ms", value(c.batch_ms)},
                    {"depth_ms", value(c.depth_ms)},
                    {"positioning_ms", value(c.positioning_ms)},
                    {"points", value(c.points)},
                    {"batch_period_s", value(c.batch_period_s)}});
  }
  nlohmann::json failures = nlohmann::json::array();
  for (const JobResult& r : input.results) {
    const nlohmann::json* success = FailedVerdict(r);
    if (success == nullptr) continue;
    failures.push_back({{"cell", r.cell},
                        {"seed", r.seed},
                        {"reason", Text(*success, "reason", "")},
                        {"failure_t_s", success->value("failure_t_s", nlohmann::json())},
                        {"light", success->value("light", nlohmann::json())}});
  }
  nlohmann::json summary = {{"kind", input.kind},
                            {"cells", list},
                            {"failures", failures},
                            {"problems", input.problems}};
  if (input.kind == "campaign") summary["campaign"] = CampaignJson(input);
  return summary;
}

}  // namespace ptisim::tools
