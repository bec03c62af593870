#include "tools/ptisim/campaign.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "sim/lighting/solar_position.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/error.h"
#include "tools/ptisim/common.h"  // ResolveDataPath

namespace ptisim::tools {
namespace {

// The value of `--set KEY=VALUE` among a job's options, "" when absent.
std::string SetValue(const std::vector<std::string>& args, const std::string& key) {
  for (size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--set" && args[i + 1].rfind(key + "=", 0) == 0)
      return args[i + 1].substr(key.size() + 1);
  }
  return "";
}

TEST(Campaign, TheSameSeedDrawsTheSameScenariosWhateverTheCount) {
  const std::vector<Scenario> a = DrawScenarios(CampaignFamily::kMiniature, 10, 3);
  const std::vector<Scenario> b = DrawScenarios(CampaignFamily::kMiniature, 4, 3);
  const std::vector<Scenario> c = DrawScenarios(CampaignFamily::kMiniature, 10, 4);
  const std::vector<SweepJob> ja = CampaignJobs(a, {});
  const std::vector<SweepJob> jb = CampaignJobs(b, {});
  const std::vector<SweepJob> jc = CampaignJobs(c, {});
  for (size_t k = 0; k < jb.size(); ++k) EXPECT_EQ(ja[k].args, jb[k].args) << k;
  size_t same = 0;
  for (size_t k = 0; k < ja.size(); ++k) same += ja[k].args == jc[k].args;
  EXPECT_EQ(same, 0u) << "another campaign seed, other scenarios";
}

TEST(Campaign, MiniatureDrawsStayInTheirRangesAndCoverEveryChoice) {
  const std::vector<Scenario> drawn = DrawScenarios(CampaignFamily::kMiniature, 400, 11);
  const sim::SceneSpec scene = sim::LoadSceneSpec(ResolveDataPath(drawn[0].scene));
  const CampaignRanges r = MiniatureRanges();
  std::set<std::string> sizes, lighting;
  std::set<bool> directions;
  double min_radius = 1e9, max_radius = -1e9, min_azimuth = 1e9, max_azimuth = -1e9;
  for (const Scenario& s : drawn) {
    EXPECT_EQ(s.scene, "scenes/miniature_t_tower.yaml");
    EXPECT_GE(s.radius_m, r.radius_min_m - 5e-4);
    EXPECT_LE(s.radius_m, r.radius_max_m + 5e-4);
    EXPECT_GE(s.altitude_m, r.altitude_min_m - 5e-4);
    EXPECT_LE(s.altitude_m, r.altitude_max_m + 5e-4);
    EXPECT_GE(s.target_height_m, r.target_min_m - 5e-4);
    EXPECT_LE(s.target_height_m, r.target_max_m + 5e-4);
    EXPECT_GE(s.start_angle_deg, -180.0);
    EXPECT_LE(s.start_angle_deg, 180.0);
    min_radius = std::min(min_radius, s.radius_m);
    max_radius = std::max(max_radius, s.radius_m);
    // The sun recomputed from the drawn date and time: within the range.
    sim::CivilDateTime local;
    ASSERT_EQ(std::sscanf(s.date.c_str(), "%d-%d-%d", &local.year, &local.month,
                          &local.day),
              3);
    ASSERT_EQ(std::sscanf(s.local_time.c_str(), "%d:%d", &local.hour, &local.minute), 2);
    EXPECT_EQ(s.utc_offset_h, 8);  // Wuhan, 114.4 deg east
    const sim::SolarPosition sun = sim::ComputeSolarPosition(
        sim::JulianDayFromLocal(local, s.utc_offset_h), scene.anchor.latitude_deg,
        scene.anchor.longitude_deg);
    EXPECT_NEAR(sun.elevation_deg, s.sun_elevation_deg, 1e-9);
    EXPECT_GE(s.sun_elevation_deg, kMinSunElevationDeg);
    EXPECT_LE(s.sun_elevation_deg, kMaxSunElevationDeg);
    min_azimuth = std::min(min_azimuth, s.sun_azimuth_deg);
    max_azimuth = std::max(max_azimuth, s.sun_azimuth_deg);
    sizes.insert(s.size);
    lighting.insert(s.lighting);
    directions.insert(s.clockwise);
    EXPECT_GE(s.world_seed, 1u);
  }
  // Uniform draws of 400 reach near both ends of each range.
  EXPECT_LT(min_radius, r.radius_min_m + 0.1);
  EXPECT_GT(max_radius, r.radius_max_m - 0.1);
  // Morning suns in the east to evening suns in the west.
  EXPECT_LT(min_azimuth, 100.0);
  EXPECT_GT(max_azimuth, 260.0);
  EXPECT_EQ(sizes.size(), kCampaignSizes.size());
  EXPECT_EQ(lighting.size(), kCampaignLighting.size());
  EXPECT_EQ(directions.size(), 2u);
}

TEST(Campaign, FullSizeOrbitsSpanTheCrossarms) {
  // double_circuit: crossarms at 22, 26 and 30 m; tower_35kv_t one at 13 m.
  const CampaignRanges one = FullSizeRanges(13.0, 13.0);
  EXPECT_DOUBLE_EQ(one.altitude_min_m, 11.5);
  EXPECT_DOUBLE_EQ(one.altitude_max_m, 14.5);
  const CampaignRanges three = FullSizeRanges(22.0, 30.0);
  EXPECT_DOUBLE_EQ(three.target_min_m, 22.0);
  EXPECT_DOUBLE_EQ(three.target_max_m, 30.0);
  std::set<std::string> scenes;
  for (const Scenario& s : DrawScenarios(CampaignFamily::kFullSize, 100, 5)) {
    scenes.insert(s.scene);
    EXPECT_GE(s.radius_m, 6.0 - 5e-4);
    EXPECT_LE(s.radius_m, 15.0 + 5e-4);
    const CampaignRanges r = s.scene == "scenes/tower_35kv_t.yaml" ? one : three;
    EXPECT_GE(s.altitude_m, r.altitude_min_m - 5e-4) << s.scene;
    EXPECT_LE(s.altitude_m, r.altitude_max_m + 5e-4) << s.scene;
  }
  EXPECT_EQ(scenes.size(), 2u);
}

TEST(Campaign, EachProfileGetsTheSunInItsOwnTerms) {
  Scenario s;
  s.scene = "scenes/miniature_t_tower.yaml";
  s.radius_m = 3.25;
  s.altitude_m = 1.5;
  s.target_height_m = 1.2;
  s.start_angle_deg = -45.5;
  s.clockwise = true;
  s.date = "2021-06-21";
  s.local_time = "09:00:00";
  s.utc_offset_h = 8;
  s.sun_azimuth_deg = 85.126;
  s.sun_elevation_deg = 41.5;
  s.size = "800x600";
  s.world_seed = 1001;
  s.lighting = "normal";
  std::vector<std::string> args = ScenarioArgs(s);
  EXPECT_EQ(SetValue(args, "plan.radius_m"), "3.250");
  EXPECT_EQ(SetValue(args, "plan.gimbal.look_at"), "[0,0,1.200]");
  EXPECT_EQ(SetValue(args, "plan.direction"), "cw");
  EXPECT_EQ(SetValue(args, "lighting.sun.date"), "2021-06-21");
  EXPECT_EQ(SetValue(args, "lighting.sun.local_time"), "09:00:00");
  EXPECT_EQ(SetValue(args, "lighting.sun.azimuth_deg"), "");
  EXPECT_EQ(args[args.size() - 2], "--seed");
  EXPECT_EQ(args.back(), "1001");
  s.lighting = "light_change";
  args = ScenarioArgs(s);
  EXPECT_EQ(SetValue(args, "lighting.sun.date"), "");
  EXPECT_EQ(SetValue(args, "lighting.sun.azimuth_deg"), "85.13");
  EXPECT_EQ(SetValue(args, "lighting.sun.elevation_deg"), "41.50");
  s.lighting = "against_sun";
  args = ScenarioArgs(s);
  EXPECT_EQ(SetValue(args, "lighting.sun.date"), "");
  EXPECT_EQ(SetValue(args, "lighting.sun.azimuth_deg"), "");
  EXPECT_TRUE(IsDrawnKey("lighting.sun.azimuth_deg"));
  EXPECT_TRUE(IsDrawnKey("plan.gimbal.look_at"));
  EXPECT_FALSE(IsDrawnKey("plan.laps"));
  EXPECT_FALSE(IsDrawnKey("lighting.sunset"));
}

TEST(Campaign, RefusesAnEmptyOrHugeCampaignAndAnUnknownFamily) {
  EXPECT_THROW(DrawScenarios(CampaignFamily::kMiniature, 0, 1), slam::InputError);
  EXPECT_THROW(DrawScenarios(CampaignFamily::kMiniature, kMaxSweepJobs + 1, 1),
               slam::InputError);
  EXPECT_THROW(ParseCampaignFamily("giant"), slam::InputError);
  EXPECT_EQ(ParseCampaignFamily("full-size"), CampaignFamily::kFullSize);
}

// A run report with the figures the campaign reads.
JobResult Job(const std::string& name, int tracked, double ate_m, double init_s,
              bool association) {
  JobResult r;
  r.name = name;
  r.command = "ptisim run --seed " + name;
  r.report = {{"tracking",
               {{"frames", 1200},
                {"tracked_frames", tracked},
                {"coverage", tracked / 1200.0},
                {"init_t_s", init_s},
                {"resets", 0}}},
              {"ate", {{"sim3", {{"rmse_m", ate_m}}}}},
              {"objects", {{"rmse_m", 0.03}}},
              {"geo", {{"rmse_m", 0.06}, {"max_m", 0.12}, {"association_correct", association}}}};
  return r;
}

TEST(Campaign, TheSummaryCountsGoalsAndPutsTheWorstFirst) {
  MergeInput input;
  input.kind = "campaign";
  input.results = {Job("job_0001", 1180, 0.008, 1.5, true),
                   Job("job_0002", 600, 0.020, 27.0, true),
                   Job("job_0003", 1170, 0.250, 2.0, false),
                   Job("job_0004", 1190, 0.012, 1.9, true)};
  const nlohmann::json j = CampaignJson(input);
  EXPECT_EQ(j["scenarios"], 4);
  std::map<std::string, int> meeting;
  for (const nlohmann::json& f : j["figures"]) {
    if (f.contains("meeting"))
      meeting[f["figure"].get<std::string>() + " " + f["goal"].get<std::string>()] = f["meeting"];
  }
  EXPECT_EQ(meeting["coverage >= 95 %"], 3);
  EXPECT_EQ(meeting["initialised after <= 3 s"], 3);
  EXPECT_EQ(meeting["ATE RMSE (Sim(3)) <= 3 cm"], 3);
  EXPECT_EQ(meeting["ATE RMSE (Sim(3)) <= 10 cm"], 3);
  EXPECT_EQ(meeting["association right right"], 3);
  // job_0003 misses three goals (two ATE bounds, association), job_0002 two.
  ASSERT_EQ(j["worst"].size(), 4u);
  EXPECT_EQ(j["worst"][0]["name"], "job_0003");
  EXPECT_EQ(j["worst"][0]["misses"], 3);
  EXPECT_EQ(j["worst"][1]["name"], "job_0002");
  const std::string text = FormatCampaign(input);
  EXPECT_NE(text.find("| coverage, % | 4 | 50.0 |"), std::string::npos) << text;
  EXPECT_NE(text.find("`ptisim run --seed job_0003`"), std::string::npos) << text;
}

}  // namespace
}  // namespace ptisim::tools
