#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/lighting/lighting.h"
#include "slam/core/error.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::sim {
namespace {

using testing::ExpectInputError;

TEST(LightingIo, EmptyFileGivesDefaults) {
  const Lighting::Options o = ParseLightingOptions("", "empty.yaml");
  EXPECT_EQ(o.profile, LightingProfile::kNormal);
  EXPECT_FALSE(o.sun.use_clock);
  EXPECT_DOUBLE_EQ(o.sun.elevation_deg, 55.0);
  EXPECT_EQ(o.exposure.mode, ExposureController::Mode::kAuto);
  EXPECT_EQ(o.file, "empty.yaml");
  EXPECT_TRUE(o.Check());
}

TEST(LightingIo, ReadsClockSunAndEveryBlock) {
  const std::string text = R"(profile: light_change
sun:
  date: 2003-10-17
  local_time: 12:30:30
  utc_offset_h: -7
  refraction: false
clouds: {coverage: 0.4, scale_m: 25, opacity: 0.6, wind_mps: [3, -1]}
light_change:
  steps:
    - {time_s: 5, level: 0.5}
    - {time_s: 9, level: 1.5, ramp_s: 0}
flashes: {rate_hz: 2, duration_s: 0.1}
exposure: {mode: fixed, gain: 0.7}
)";
  const Lighting::Options o = ParseLightingOptions(text, "full.yaml");
  EXPECT_EQ(o.profile, LightingProfile::kLightChange);
  EXPECT_TRUE(o.sun.use_clock);
  EXPECT_EQ(o.sun.local_time.year, 2003);
  EXPECT_EQ(o.sun.local_time.month, 10);
  EXPECT_EQ(o.sun.local_time.day, 17);
  EXPECT_EQ(o.sun.local_time.hour, 12);
  EXPECT_EQ(o.sun.local_time.minute, 30);
  EXPECT_DOUBLE_EQ(o.sun.local_time.second, 30.0);
  EXPECT_DOUBLE_EQ(o.sun.utc_offset_h, -7.0);
  EXPECT_FALSE(o.sun.refraction);
  EXPECT_DOUBLE_EQ(o.clouds.wind_mps.y(), -1.0);
  ASSERT_EQ(o.light_change.steps.size(), 2u);
  EXPECT_DOUBLE_EQ(o.light_change.steps[0].ramp_s, 1.0);
  EXPECT_DOUBLE_EQ(o.light_change.steps[1].level, 1.5);
  EXPECT_DOUBLE_EQ(o.flashes.rate_hz, 2.0);
  EXPECT_EQ(o.exposure.mode, ExposureController::Mode::kFixed);
  EXPECT_DOUBLE_EQ(o.exposure.gain, 0.7);
  EXPECT_TRUE(o.Check());
}

TEST(LightingIo, MalformedValueNamesFileLineAndField) {
  ExpectInputError(
      [] {
        ParseLightingOptions("profile: normal\nsun:\n  elevation_deg: high\n", "b.yaml");
      },
      {"b.yaml:3", "sun.elevation_deg", "number"});
  ExpectInputError([] { ParseLightingOptions("sky:\n  zenith: [0.1, 0.2]\n", "c.yaml"); },
                   {"c.yaml:2", "sky.zenith", "three numbers"});
  ExpectInputError([] { ParseLightingOptions("clouds:\n  opacity: 1.5\n", "o.yaml"); },
                   {"o.yaml:2", "clouds.opacity", "outside [0, 1]"});
}

TEST(LightingIo, UnknownFieldIsRejected) {
  ExpectInputError([] { ParseLightingOptions("sun:\n  azimut_deg: 30\n", "u.yaml"); },
                   {"u.yaml:2", "sun.azimut_deg", "unknown field"});
  ExpectInputError([] { ParseLightingOptions("profile: normal\nlights: 3\n", "v.yaml"); },
                   {"v.yaml:2", "lights", "unknown field"});
  ExpectInputError(
      [] {
        ParseLightingOptions("light_change:\n  steps:\n    - {time_s: 1, levl: 2}\n",
                             "w.yaml");
      },
      {"w.yaml:3", "light_change.steps[0]"});
}

TEST(LightingIo, BadProfileListsTheChoices) {
  ExpectInputError([] { ParseLightingOptions("profile: disco\n", "p.yaml"); },
                   {"p.yaml:1", "profile", "normal, light_change, against_sun, flashes"});
  ExpectInputError([] { ParseLightingOptions("exposure: {mode: manual}\n", "e.yaml"); },
                   {"e.yaml:1", "exposure.mode", "fixed, auto"});
}

TEST(LightingIo, SunByAnglesOrByClockNotBoth) {
  ExpectInputError(
      [] {
        ParseLightingOptions(
            "sun:\n  azimuth_deg: 90\n  date: 2021-06-01\n  local_time: 10:00:00\n"
            "  utc_offset_h: 8\n",
            "s.yaml");
      },
      {"s.yaml:3", "sun.date", "not both"});
  ExpectInputError(
      [] {
        ParseLightingOptions("sun:\n  date: 2021-06-01\n  utc_offset_h: 8\n", "m.yaml");
      },
      {"m.yaml", "sun.local_time", "missing"});
}

TEST(LightingIo, BadDatesAndTimesAreRejected) {
  auto clock = [](const std::string& date, const std::string& time) {
    return "sun:\n  date: " + date + "\n  local_time: \"" + time +
           "\"\n  utc_offset_h: 8\n";
  };
  ExpectInputError(
      [&] { ParseLightingOptions(clock("2021-02-30", "10:00:00"), "d.yaml"); },
      {"d.yaml:2", "sun.date", "not a date"});
  ExpectInputError(
      [&] { ParseLightingOptions(clock("15/10/2021", "10:00:00"), "d.yaml"); },
      {"d.yaml:2", "sun.date", "YYYY-MM-DD"});
  ExpectInputError(
      [&] { ParseLightingOptions(clock("2021-10-15", "25:00:00"), "t.yaml"); },
      {"t.yaml:3", "sun.local_time", "not a time of day"});
  ExpectInputError([&] { ParseLightingOptions(clock("2021-10-15", "10h30"), "t.yaml"); },
                   {"t.yaml:3", "sun.local_time", "HH:MM:SS"});
  const Lighting::Options o =
      ParseLightingOptions(clock("2021-10-15", "07:05"), "ok.yaml");  // seconds optional
  EXPECT_EQ(o.sun.local_time.hour, 7);
  EXPECT_EQ(o.sun.local_time.minute, 5);
}

TEST(LightingIo, CrossFieldRulesNameTheField) {
  ExpectInputError(
      [] {
        ParseLightingOptions(
            "light_change:\n  steps:\n    - {time_s: 10, level: 0.5, ramp_s: 3}\n"
            "    - {time_s: 12, level: 1.0}\n",
            "o.yaml");
      },
      {"o.yaml:4", "light_change.steps[1].time_s", "time order"});
  ExpectInputError(
      [] {
        ParseLightingOptions("flashes:\n  rate_hz: 4\n  duration_s: 0.5\n", "f.yaml");
      },
      {"f.yaml:3", "flashes.duration_s", "1 / rate_hz"});
  ExpectInputError(
      [] { ParseLightingOptions("exposure:\n  min_gain: 2\n  max_gain: 1\n", "g.yaml"); },
      {"g.yaml:3", "exposure.max_gain", "min_gain"});
  ExpectInputError(
      [] { ParseLightingOptions("clouds:\n  wind_mps: [1, 2, 3]\n", "w.yaml"); },
      {"w.yaml:2", "clouds.wind_mps", "two numbers"});
}

TEST(LightingIo, SyntaxErrorAndMissingFile) {
  ExpectInputError([] { ParseLightingOptions("sun:\n  irradiance: [1\n", "s.yaml"); },
                   {"s.yaml:", "syntax"});
  ExpectInputError([] { LoadLightingOptions("/nonexistent/lighting.yaml"); },
                   {"/nonexistent/lighting.yaml", "cannot open"});
}

TEST(LightingIo, OverridesApplyAndAreChecked) {
  const Lighting::Options o = LoadLightingOptions(
      "scenes/lighting/against_sun.yaml",
      {{"lighting.against_sun.elevation_deg", "5"}, {"scene.tower.panels", "9"}});
  EXPECT_DOUBLE_EQ(o.against_sun.elevation_deg, 5.0);
  const Lighting::Options p = LoadLightingOptions("scenes/lighting/light_change.yaml",
                                                  {{"lighting.profile", "normal"}});
  EXPECT_EQ(p.profile, LightingProfile::kNormal);  // other profiles' blocks are allowed
  ExpectInputError(
      [] {
        LoadLightingOptions("scenes/lighting/normal.yaml",
                            {{"lighting.exposure.adaptation_s", "-1"}});
      },
      {"exposure.adaptation_s", "outside"});
  ExpectInputError(
      [] {
        LoadLightingOptions("scenes/lighting/normal.yaml",
                            {{"lighting.sun.azimuth_deg", "3"}});
      },
      {"normal.yaml", "not both"});
}

}  // namespace
}  // namespace ptisim::sim
