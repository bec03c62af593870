#include "tools/ptisim/campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "sim/lighting/solar_position.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/error.h"
#include "slam/core/random.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

// The full-size scenes a full-size scenario flies around.
const std::vector<std::string> kFullSizeScenes = {"scenes/tower_35kv_t.yaml",
                                                  "scenes/double_circuit.yaml"};
constexpr char kMiniatureScene[] = "scenes/miniature_t_tower.yaml";
// The narrowest band full-size altitudes and targets are drawn from, metres.
constexpr double kMinFullSizeBandM = 3.0;
// Every draw of a sun date and time that misses the elevation range is
// drawn again; a site where this many miss in a row has no such sun.
constexpr int kMaxSunDraws = 10000;

// What a scenario needs to know of its scene.
struct SceneFacts {
  double latitude_deg = 0, longitude_deg = 0;
  double lowest_crossarm_m = 0, highest_crossarm_m = 0;
};

SceneFacts ReadSceneFacts(const std::string& scene) {
  const sim::SceneSpec spec = sim::LoadSceneSpec(ResolveDataPath(scene));
  SceneFacts facts{spec.anchor.latitude_deg, spec.anchor.longitude_deg, 0, 0};
  if (spec.tower.crossarms.empty()) {
    throw slam::InputError(slam::InputLocation{scene, 0, 0, "tower.crossarms"},
                           "a full-size campaign scene needs at least one crossarm");
  }
  facts.lowest_crossarm_m = facts.highest_crossarm_m = spec.tower.crossarms[0].height_m;
  for (const sim::CrossarmSpec& arm : spec.tower.crossarms) {
    facts.lowest_crossarm_m = std::min(facts.lowest_crossarm_m, arm.height_m);
    facts.highest_crossarm_m = std::max(facts.highest_crossarm_m, arm.height_m);
  }
  return facts;
}

// `value` with `digits` decimals.
std::string Digits(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

// A date of 2021 and a local time, uniform, until the sun at the site is
// within the elevation range; fills the scenario's sun fields.
void DrawSun(const SceneFacts& site, slam::Rng* rng, Scenario* s) {
  static constexpr int kDaysBefore[] = {0,   31,  59,  90,  120, 151,
                                        181, 212, 243, 273, 304, 334, 365};
  s->utc_offset_h = static_cast<int>(std::lround(site.longitude_deg / 15.0));
  for (int attempt = 0; attempt < kMaxSunDraws; ++attempt) {
    const int day_of_year = static_cast<int>(rng->UniformInt(0, 364));
    const int minute_of_day = static_cast<int>(rng->UniformInt(0, 24 * 60 - 1));
    int month = 1;
    while (day_of_year >= kDaysBefore[month]) ++month;
    sim::CivilDateTime local{2021, month, day_of_year - kDaysBefore[month - 1] + 1,
                             minute_of_day / 60, minute_of_day % 60, 0.0};
    const sim::SolarPosition sun = sim::ComputeSolarPosition(
        sim::JulianDayFromLocal(local, s->utc_offset_h), site.latitude_deg,
        site.longitude_deg);
    if (sun.elevation_deg < kMinSunElevationDeg || sun.elevation_deg > kMaxSunElevationDeg)
      continue;
    char date[16], time[16];
    std::snprintf(date, sizeof(date), "2021-%02d-%02d", local.month, local.day);
    std::snprintf(time, sizeof(time), "%02d:%02d:00", local.hour, local.minute);
    s->date = date;
    s->local_time = time;
    s->sun_azimuth_deg = sun.azimuth_deg;
    s->sun_elevation_deg = sun.elevation_deg;
    return;
  }
  throw slam::InputError(slam::InputLocation{s->scene, 0, 0, "anchor"},
                         "the sun never stands " + Digits(kMinSunElevationDeg, 0) + "-" +
                             Digits(kMaxSunElevationDeg, 0) + " deg high at this site");
}

// Rounded for the command line: millimetres and tenths of a degree are
// finer than anything the runs resolve, and the manifest stays readable.
double Round(double value, double step) { return std::round(value / step) * step; }

}  // namespace

CampaignFamily ParseCampaignFamily(const std::string& text) {
  if (text == "miniature") return CampaignFamily::kMiniature;
  if (text == "full-size") return CampaignFamily::kFullSize;
  throw slam::InputError(slam::InputLocation{"--family", 0, 0, ""},
                         "expected miniature or full-size, got '" + text + "'");
}

CampaignRanges MiniatureRanges() { return {2.2, 4.5, 1.1, 2.6, 1.0, 1.8}; }

CampaignRanges FullSizeRanges(double lowest_crossarm_m, double highest_crossarm_m) {
  const double middle = 0.5 * (lowest_crossarm_m + highest_crossarm_m);
  const double half = 0.5 * std::max(kMinFullSizeBandM, highest_crossarm_m - lowest_crossarm_m);
  return {6.0, 15.0, middle - half, middle + half, middle - half, middle + half};
}

std::vector<Scenario> DrawScenarios(CampaignFamily family, size_t count,
                                    uint64_t campaign_seed) {
  if (count == 0 || count > kMaxSweepJobs) {
    throw slam::InputError(slam::InputLocation{"--count", 0, 0, ""},
                           "expected 1 to " + std::to_string(kMaxSweepJobs) +
                               " scenarios, got " + std::to_string(count));
  }
  std::vector<std::string> scenes = {kMiniatureScene};
  if (family == CampaignFamily::kFullSize) scenes = kFullSizeScenes;
  std::vector<SceneFacts> facts;
  for (const std::string& scene : scenes) facts.push_back(ReadSceneFacts(scene));

  slam::Rng rng(slam::HashCombine(campaign_seed, 0x63616d706169676eULL));  // "campaign"
  std::vector<Scenario> scenarios;
  for (size_t k = 0; k < count; ++k) {
    // Each scenario from its own stream: scenario k is the same whatever the count.
    slam::Rng draw(slam::HashCombine(rng.Fork(), k));
    Scenario s;
    const size_t scene = static_cast<size_t>(
        draw.UniformInt(0, static_cast<int64_t>(scenes.size()) - 1));
    s.scene = scenes[scene];
    const CampaignRanges r =
        family == CampaignFamily::kMiniature
            ? MiniatureRanges()
            : FullSizeRanges(facts[scene].lowest_crossarm_m, facts[scene].highest_crossarm_m);
    // One draw a statement: the order is the same with every compiler.
    s.radius_m = Round(draw.Uniform(r.radius_min_m, r.radius_max_m), 0.001);
    s.altitude_m = Round(draw.Uniform(r.altitude_min_m, r.altitude_max_m), 0.001);
    s.target_height_m = Round(draw.Uniform(r.target_min_m, r.target_max_m), 0.001);
    s.start_angle_deg = Round(draw.Uniform(-180.0, 180.0), 0.1);
    s.clockwise = draw.Uniform() < 0.5;
    s.lighting = kCampaignLighting[static_cast<size_t>(
        draw.UniformInt(0, static_cast<int64_t>(kCampaignLighting.size()) - 1))];
    DrawSun(facts[scene], &draw, &s);
    s.size = kCampaignSizes[static_cast<size_t>(
        draw.UniformInt(0, static_cast<int64_t>(kCampaignSizes.size()) - 1))];
    s.world_seed = static_cast<uint64_t>(draw.UniformInt(1, 999999));
    scenarios.push_back(std::move(s));
  }
  return scenarios;
}

std::vector<std::string> ScenarioArgs(const Scenario& s) {
  // Absolute, so that a job's line runs from any folder.
  const auto file = [](const std::string& path) {
    return std::filesystem::absolute(ResolveDataPath(path)).lexically_normal().string();
  };
  std::vector<std::string> args = {
      "--scene",
      file(s.scene),
      "--plan",
      file("flightplans/circumvolant.yaml"),
      "--lighting",
      file("scenes/lighting/" + s.lighting + ".yaml"),
      "--size",
      s.size,
      "--set",
      "plan.radius_m=" + Digits(s.radius_m, 3),
      "--set",
      "plan.altitude_m=" + Digits(s.altitude_m, 3),
      "--set",
      "plan.gimbal.look_at=[0,0," + Digits(s.target_height_m, 3) + "]",
      "--set",
      "plan.start_angle_deg=" + Digits(s.start_angle_deg, 1),
      "--set",
      std::string("plan.direction=") + (s.clockwise ? "cw" : "ccw"),
  };
  const auto set = [&](const std::string& key_value) {
    args.push_back("--set");
    args.push_back(key_value);
  };
  if (s.lighting == "normal") {
    set("lighting.sun.date=" + s.date);
    set("lighting.sun.local_time=" + s.local_time);
    set("lighting.sun.utc_offset_h=" + std::to_string(s.utc_offset_h));
  } else if (s.lighting != "against_sun") {
    set("lighting.sun.azimuth_deg=" + Digits(s.sun_azimuth_deg, 2));
    set("lighting.sun.elevation_deg=" + Digits(s.sun_elevation_deg, 2));
  }
  args.push_back("--seed");
  args.push_back(std::to_string(s.world_seed));
  return args;
}

std::vector<SweepJob> CampaignJobs(const std::vector<Scenario>& scenarios,
                                   const std::vector<std::string>& fixed) {
  std::vector<SweepJob> jobs;
  for (const Scenario& s : scenarios) {
    SweepJob job;
    char name[32];
    std::snprintf(name, sizeof(name), "job_%04zu", jobs.size() + 1);
    job.name = name;
    job.cell = std::string("scenario ") + (name + 4);
    job.point = {
        {"scene", s.scene},
        {"radius_m", Digits(s.radius_m, 3)},
        {"altitude_m", Digits(s.altitude_m, 3)},
        {"target_height_m", Digits(s.target_height_m, 3)},
        {"start_angle_deg", Digits(s.start_angle_deg, 1)},
        {"direction", s.clockwise ? "cw" : "ccw"},
        {"lighting", s.lighting},
        {"sun", s.date + " " + s.local_time + " UTC" + (s.utc_offset_h >= 0 ? "+" : "") +
                    std::to_string(s.utc_offset_h)},
        {"sun_azimuth_deg", Digits(s.sun_azimuth_deg, 1)},
        {"sun_elevation_deg", Digits(s.sun_elevation_deg, 1)},
        {"size", s.size},
        {"seed", std::to_string(s.world_seed)}};
    job.seed = s.world_seed;
    job.args = fixed;
    const std::vector<std::string> own = ScenarioArgs(s);
    job.args.insert(job.args.end(), own.begin(), own.end());
    jobs.push_back(std::move(job));
  }
  return jobs;
}

bool IsDrawnKey(const std::string& key) {
  for (const char* drawn :
       {"plan.radius_m", "plan.altitude_m", "plan.gimbal", "plan.start_angle_deg",
        "plan.direction", "lighting.sun"}) {
    const std::string d = drawn;
    if (key == d || key.rfind(d + ".", 0) == 0) return true;
  }
  return false;
}

namespace {

// One figure of the distribution: where a job's report has it, and its goal.
struct CampaignMetric {
  enum class Goal { kNone, kAtMost, kAtLeast };
  const char* name;
  const char* unit;  // of the table, "" for counts and flags
  double scale;      // report units to the table's
  const char* path;  // in report.json
  Goal goal = Goal::kNone;
  double limit = 0;             // in the table's units
  const char* label = nullptr;  // the goal's text when not "<= limit unit"

  bool HasGoal() const { return goal != Goal::kNone; }
  bool Meets(double v) const { return goal == Goal::kAtMost ? v <= limit : v >= limit; }
  std::string GoalText() const {
    if (!HasGoal()) return "-";
    if (label != nullptr) return label;
    return (goal == Goal::kAtMost ? "<= " : ">= ") + Digits(limit, 0) + " " + unit;
  }
  // The figure in the table's units, if the report has it.
  std::optional<double> Value(const nlohmann::json& report) const {
    const std::optional<double> v = ReportNumber(report, path);
    if (!v) return std::nullopt;
    return *v * scale;
  }
};

using Goal = CampaignMetric::Goal;
const CampaignMetric kMetrics[] = {
    {"coverage", "%", 100, "tracking.coverage", Goal::kAtLeast, 95},
    {"initialised after", "s", 1, "tracking.init_t_s", Goal::kAtMost, 3},
    {"ATE RMSE (Sim(3))", "cm", 100, "ate.sim3.rmse_m", Goal::kAtMost, 3},
    {"ATE RMSE (Sim(3))", "cm", 100, "ate.sim3.rmse_m", Goal::kAtMost, 10},
    {"object RMSE", "cm", 100, "objects.rmse_m", Goal::kAtMost, 5},
    {"geo RMSE", "cm", 100, "geo.rmse_m", Goal::kAtMost, 10},
    {"geo max", "cm", 100, "geo.max_m", Goal::kAtMost, 20},
    {"association right", "", 1, "geo.association_correct", Goal::kAtLeast, 1, "right"},
    {"resets", "", 1, "tracking.resets"},
    {"map merges", "", 1, "atlas.merges"},
};

struct MetricStats {
  size_t n = 0;  // jobs that have the figure
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
  size_t met = 0;  // jobs that meet the goal (a job without the figure does not)
};

MetricStats Stats(const CampaignMetric& m, const std::vector<JobResult>& results) {
  std::vector<double> values;
  MetricStats s;
  for (const JobResult& r : results) {
    const std::optional<double> v = m.Value(r.report);
    if (!v) continue;
    values.push_back(*v);
    if (m.HasGoal() && m.Meets(*v)) ++s.met;
  }
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  // The value at fraction q of the sorted values (linear between neighbours).
  const auto quantile = [&values](double q) {
    const double at = q * static_cast<double>(values.size() - 1);
    const size_t i = static_cast<size_t>(at);
    if (i + 1 >= values.size()) return values.back();
    return values[i] + (at - static_cast<double>(i)) * (values[i + 1] - values[i]);
  };
  s.min = values.front();
  s.q1 = quantile(0.25);
  s.median = quantile(0.5);
  s.q3 = quantile(0.75);
  s.max = values.back();
  return s;
}

// Goals a job misses (a missing figure counts as missed).
int Misses(const JobResult& r) {
  int misses = 0;
  for (const CampaignMetric& m : kMetrics) {
    if (!m.HasGoal()) continue;
    const std::optional<double> v = m.Value(r.report);
    if (!v || !m.Meets(*v)) ++misses;
  }
  return misses;
}

// A job in the ranking of the worst.
struct Ranked {
  const JobResult* job;
  int misses;
  double coverage, ate_m;  // a missing figure ranks worst
};

// The worst jobs first: most goals missed, then least coverage, then most ATE.
std::vector<Ranked> Worst(const std::vector<JobResult>& results, size_t count) {
  std::vector<Ranked> order;
  for (const JobResult& r : results) {
    order.push_back({&r, Misses(r),
                     ReportNumber(r.report, "tracking.coverage").value_or(0),
                     ReportNumber(r.report, "ate.sim3.rmse_m").value_or(1e9)});
  }
  std::stable_sort(order.begin(), order.end(), [](const Ranked& a, const Ranked& b) {
    if (a.misses != b.misses) return a.misses > b.misses;
    if (a.coverage != b.coverage) return a.coverage < b.coverage;
    return a.ate_m > b.ate_m;
  });
  if (order.size() > count) order.resize(count);
  return order;
}

// A figure as the table prints it.
std::string Cell(double v, const std::string& unit) {
  return Digits(v, unit == "s" ? 2 : unit.empty() ? 0 : 1);
}

std::string ScenarioText(const JobResult& r) {
  std::string text;
  for (const auto& [axis, value] : r.point) {
    if (axis == "sun_azimuth_deg" || axis == "sun_elevation_deg") continue;
    text += (text.empty() ? "" : ", ") + axis + " " + value;
  }
  return text;
}

}  // namespace

std::string FormatCampaign(const MergeInput& input) {
  const size_t n = input.results.size();
  std::string text = "Campaign: " + std::to_string(n) +
                     " scenarios merged (a figure a job lacks counts as a missed goal)\n\n";
  text += "| figure | jobs | min | 25 % | median | 75 % | max | goal | jobs meeting it |\n";
  text += "|---|---|---|---|---|---|---|---|---|\n";
  for (const CampaignMetric& m : kMetrics) {
    const MetricStats s = Stats(m, input.results);
    text += "| " + std::string(m.name) + (*m.unit ? ", " + std::string(m.unit) : "") +
            " | " + std::to_string(s.n) + " | ";
    if (s.n == 0) {
      text += "- | - | - | - | - | ";
    } else {
      for (double v : {s.min, s.q1, s.median, s.q3, s.max}) text += Cell(v, m.unit) + " | ";
    }
    text += m.GoalText() + " | " +
            (m.HasGoal() ? std::to_string(s.met) + " of " + std::to_string(n) : "-") +
            " |\n";
  }
  text += "\nThe five worst scenarios (most goals missed, then least coverage):\n\n";
  for (const Ranked& w : Worst(input.results, 5)) {
    const JobResult& r = *w.job;
    const auto ate = ReportNumber(r.report, "ate.sim3.rmse_m");
    const auto coverage = ReportNumber(r.report, "tracking.coverage");
    text += "- " + r.name + ": misses " + std::to_string(w.misses) + " goals; coverage " +
            (coverage ? Digits(100 * *coverage, 1) + " %" : std::string("-")) + ", ATE " +
            (ate ? Digits(100 * *ate, 2) + " cm" : std::string("-")) + "; " +
            ScenarioText(r) + "\n";
    if (!r.command.empty()) text += "  `" + r.command + "`\n";
  }
  return text;
}

nlohmann::json CampaignJson(const MergeInput& input) {
  nlohmann::json figures = nlohmann::json::array();
  for (const CampaignMetric& m : kMetrics) {
    const MetricStats s = Stats(m, input.results);
    nlohmann::json f = {{"figure", m.name}, {"unit", m.unit}, {"jobs", s.n}};
    if (s.n > 0) {
      f["min"] = s.min;
      f["q1"] = s.q1;
      f["median"] = s.median;
      f["q3"] = s.q3;
      f["max"] = s.max;
    }
    if (m.HasGoal()) {
      f["goal"] = m.GoalText();
      f["meeting"] = s.met;
    }
    figures.push_back(f);
  }
  nlohmann::json worst = nlohmann::json::array();
  for (const Ranked& w : Worst(input.results, 5))
    worst.push_back(
        {{"name", w.job->name}, {"misses", w.misses}, {"command", w.job->command}});
  return {{"scenarios", input.results.size()}, {"figures", figures}, {"worst", worst}};
}

}  // namespace ptisim::tools
