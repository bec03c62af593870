#pragma once
// Randomized-scenario campaigns (`ptisim campaign`): K scenarios drawn under
// one campaign seed from the ranges below, each a self-contained `ptisim run`
// job of the sweep machinery (tools/ptisim/sweep.h: local pool, --emit-jobs
// for GNU parallel and Slurm, --resume, merge), and the distribution of their
// results. Robustness is measured on scenarios nobody looked at while
// tuning: the ranges are fixed here and documented in docs/campaign.md.
//
// The scenario of every job is written out in full on its command line
// (--scene, --plan, --lighting, --size, --seed and --set plan.* /
// lighting.sun.* values) and in sweep.json's point, so any one reruns alone.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/ptisim/sweep.h"

namespace ptisim::tools {

// The miniature T tower on the roof (scenes/miniature_t_tower.yaml), or the
// full-size towers (scenes/tower_35kv_t.yaml, scenes/double_circuit.yaml).
enum class CampaignFamily { kMiniature, kFullSize };

// `--family`: "miniature" or "full-size"; InputError naming --family.
CampaignFamily ParseCampaignFamily(const std::string& text);

// The ranges scenarios are drawn from, each uniformly.
struct CampaignRanges {
  double radius_min_m, radius_max_m;      // orbit radius about the tower axis
  double altitude_min_m, altitude_max_m;  // orbit height
  double target_min_m, target_max_m;      // height of the gimbal's look-at point
};
// Miniature: radius 2.2-4.5 m, altitude 1.1-2.6 m, target 1.0-1.8 m (the
// strings' centres: 0.98-1.18 m on the stands, 1.53-1.88 m on the crossarm).
CampaignRanges MiniatureRanges();
// Full-size, for a scene whose crossarms span [lowest, highest] m: radius
// 6-15 m; altitude and target from the lowest to the highest crossarm,
// widened to a band of at least 3 m about their middle (a one-crossarm tower
// such as tower_35kv_t, crossarm at 13 m, gets 11.5-14.5 m).
CampaignRanges FullSizeRanges(double lowest_crossarm_m, double highest_crossarm_m);

// Sun elevations a drawn scenario may have at t = 0, degrees.
inline constexpr double kMinSunElevationDeg = 10.0;
inline constexpr double kMaxSunElevationDeg = 75.0;
// Image sizes drawn from (the horizontal field of view is kept).
inline const std::vector<std::string> kCampaignSizes = {"512x384", "640x480", "800x600",
                                                        "1024x768"};
// Lighting profiles drawn from (scenes/lighting/NAME.yaml).
inline const std::vector<std::string> kCampaignLighting = {"normal", "light_change",
                                                           "flashes", "against_sun"};

// One drawn scenario.
struct Scenario {
  std::string scene;  // scene file, relative to the data folder
  double radius_m = 0, altitude_m = 0, target_height_m = 0;
  double start_angle_deg = 0;  // from east, counter-clockwise
  bool clockwise = false;
  std::string lighting;  // one of kCampaignLighting
  // The sun at t = 0: a local date and time at the scene's site (its zone
  // the site's longitude / 15 h, rounded), and where that puts the sun.
  std::string date, local_time;  // "2021-06-21", "09:00:00"
  int utc_offset_h = 0;
  double sun_azimuth_deg = 0, sun_elevation_deg = 0;
  std::string size;         // WxH, one of kCampaignSizes
  uint64_t world_seed = 1;  // the run's --seed
};

// `count` scenarios (at most kMaxSweepJobs) of `family`, the same for the
// same campaign seed on every machine. The sun's date is uniform over the
// year and its local time over the day, kept when the sun's elevation at the
// scene's site is within [kMinSunElevationDeg, kMaxSunElevationDeg]; its
// azimuth is what that date and time give (relative to the flight it is
// uniform, the orbit's start angle being uniform).
std::vector<Scenario> DrawScenarios(CampaignFamily family, size_t count,
                                    uint64_t campaign_seed);

// The `ptisim run` options that pin a scenario. The sun: the clock fields
// under `normal` (its file gives the sun by the clock), the angles the clock
// gives under `light_change` and `flashes` (their files give angles), none
// under `against_sun` (that profile places the sun in view by itself).
std::vector<std::string> ScenarioArgs(const Scenario& scenario);

// One job per scenario: `fixed` options, then the scenario's; its point the
// drawn values, its cell "scenario NNNN".
std::vector<SweepJob> CampaignJobs(const std::vector<Scenario>& scenarios,
                                   const std::vector<std::string>& fixed);

// The `--set` keys a campaign draws, which its --set may not fix.
bool IsDrawnKey(const std::string& key);

// The distribution over a campaign's merged jobs (markdown): coverage,
// frames before initialisation, ATE, object and geo error, association,
// resets, each with its quartiles and how many jobs meet the goals of
// docs/campaign.md, then the five worst jobs with their command lines.
std::string FormatCampaign(const MergeInput& input);
// The same as JSON (summary.json's "campaign").
nlohmann::json CampaignJson(const MergeInput& input);

}  // namespace ptisim::tools
