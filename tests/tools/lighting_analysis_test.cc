#include "tools/ptisim/lighting_analysis.h"

#include <gtest/gtest.h>

namespace ptisim::tools {
namespace {

// 20 Hz light, the sun's luminance at `level(t)`, 60 deg from the optical
// axis, nothing saturated or glinting.
template <typename Level>
std::vector<sim::LightingRecord> Light(double seconds, Level level) {
  std::vector<sim::LightingRecord> light;
  for (int k = 0; k <= static_cast<int>(seconds * 20); ++k) {
    sim::LightingRecord r;
    r.t_s = k / 20.0;
    r.sun_luminance = level(r.t_s);
    r.cloud_coverage = 0.3;
    r.sun_angle_deg = 60.0;
    r.saturated_fraction = 0.0;
    r.glint_fraction = 0.0;
    light.push_back(r);
  }
  return light;
}

double Steady(double) { return 1.0; }

TEST(LightingEvents, AStepRampIsOneEventAndSteadyLightNone) {
  // Down to 30 % over 1.5 s from t = 18 s, as light_change.yaml does.
  const auto ramp = [](double t) {
    return t < 18 ? 1.0 : t > 19.5 ? 0.3 : 1.0 - 0.7 * (t - 18) / 1.5;
  };
  const std::vector<double> events = LightingEvents(Light(30, ramp));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_GT(events[0], 18.0);
  EXPECT_LT(events[0], 19.5);
  EXPECT_TRUE(LightingEvents(Light(30, Steady)).empty());
  // Slow drift (5 % a second) is no event.
  EXPECT_TRUE(LightingEvents(Light(10, [](double t) { return 1.0 - 0.05 * t; })).empty());
}

TEST(LightingEvents, CloudCoverStepsCount) {
  std::vector<sim::LightingRecord> light = Light(10, Steady);
  for (sim::LightingRecord& r : light) r.cloud_coverage = r.t_s < 5 ? 0.1 : 0.6;
  const std::vector<double> events = LightingEvents(light);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0], 5.0, 1e-9);
}

TEST(FailureLight, BenignLightHasNoCondition) {
  const FailureLight f = DescribeFailureLight(Light(10, Steady), 5.0);
  EXPECT_TRUE(f.conditions.empty());
  EXPECT_DOUBLE_EQ(f.sun_angle_deg, 60.0);
  EXPECT_DOUBLE_EQ(f.min_sun_angle_deg, 60.0);
  EXPECT_EQ(FailureLightSummary(ToJson(f)).rfind("benign light", 0), 0u);
}

TEST(FailureLight, NamesWhatWasAdverseInTheLeadUp) {
  std::vector<sim::LightingRecord> light = Light(10, Steady);
  for (sim::LightingRecord& r : light) {
    // A glance into the sun 1 s before the failure at 6 s, with saturation
    // and glints at that moment; earlier (outside the 2 s lead-up) worse.
    if (r.t_s > 4.9 && r.t_s < 5.1) {
      r.sun_angle_deg = 12.0;
      r.saturated_fraction = 0.2;
      r.glint_fraction = 0.03;
    }
    if (r.t_s < 3.0) r.sun_angle_deg = 2.0;
  }
  const FailureLight f = DescribeFailureLight(light, 6.0);
  EXPECT_DOUBLE_EQ(f.sun_angle_deg, 60.0);  // at the failure itself
  EXPECT_DOUBLE_EQ(f.min_sun_angle_deg, 12.0);
  EXPECT_DOUBLE_EQ(f.max_saturated_fraction, 0.2);
  EXPECT_DOUBLE_EQ(f.max_glint_fraction, 0.03);
  ASSERT_EQ(f.conditions.size(), 3u);
  EXPECT_EQ(f.conditions[0], "sun 12 deg from the optical axis");
  EXPECT_EQ(f.conditions[1], "saturated 20.0 %");
  EXPECT_EQ(f.conditions[2], "glints 3.0 %");
  EXPECT_NE(FailureLightSummary(ToJson(f)).find("sun 12 deg"), std::string::npos);
}

TEST(FailureLight, ALightStepBeforeTheFailureCounts) {
  const auto dim = [](double t) { return t < 4.0 ? 1.0 : 0.4; };
  EXPECT_NEAR(DescribeFailureLight(Light(10, dim), 5.0).luminance_change, 0.6, 1e-9);
  ASSERT_EQ(DescribeFailureLight(Light(10, dim), 5.0).conditions.size(), 1u);
  // Three seconds after the step it is out of the lead-up.
  EXPECT_TRUE(DescribeFailureLight(Light(10, dim), 7.5).conditions.empty());
}

TEST(FailureLight, BeforeTheFirstRecordUsesIt) {
  const FailureLight f = DescribeFailureLight(Light(1, Steady), -3.0);
  EXPECT_DOUBLE_EQ(f.sun_angle_deg, 60.0);
}

}  // namespace
}  // namespace ptisim::tools
