#include "sim/lighting/lighting.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/lighting/lighting_record.h"

namespace ptisim::sim {
namespace {

const char* const kPresets[] = {"normal", "light_change", "against_sun", "flashes"};

Lighting LoadPreset(const std::string& name, uint64_t seed = 1) {
  Lighting::Options o = LoadLightingOptions("scenes/lighting/" + name + ".yaml");
  o.seed = seed;
  return Lighting(o, GeodeticAnchor{});
}

float Luminance(const Eigen::Vector3f& rgb) {
  return 0.2126f * rgb.x() + 0.7152f * rgb.y() + 0.0722f * rgb.z();
}

bool SameSunSky(const SunSky& a, const SunSky& b) {
  return a.sun_direction == b.sun_direction && a.sun_irradiance == b.sun_irradiance &&
         a.sky_zenith == b.sky_zenith && a.sky_horizon == b.sky_horizon &&
         a.ground_bounce == b.ground_bounce && a.aureole == b.aureole &&
         a.veiling_glare == b.veiling_glare && a.cloud_coverage == b.cloud_coverage &&
         a.cloud_offset_m == b.cloud_offset_m;
}

TEST(Lighting, EveryPresetGivesFiniteLightFor60Seconds) {
  for (const char* name : kPresets) {
    const Lighting lighting = LoadPreset(name);
    EXPECT_EQ(LightingProfileName(lighting.options().profile), name);
    for (double t = 0.0; t <= 60.0; t += 0.05) {
      const SunSky s = lighting.At(t);
      ASSERT_TRUE(s.sun_direction.allFinite()) << name << " t " << t;
      EXPECT_NEAR(s.sun_direction.norm(), 1.0, 1e-9);
      ASSERT_TRUE(s.sun_irradiance.allFinite() && s.sky_zenith.allFinite() &&
                  s.sky_horizon.allFinite() && s.ground_bounce.allFinite())
          << name << " t " << t;
      EXPECT_GE(s.sun_irradiance.minCoeff(), 0.0f);
      EXPECT_GT(Luminance(s.sun_irradiance), 0.1f) << name << " t " << t;
      EXPECT_GE(s.sky_zenith.minCoeff(), 0.0f);
      const CloudState c = lighting.CloudsAt(t);
      EXPECT_TRUE(c.offset_m.allFinite());
      EXPECT_GE(c.coverage, 0.0f);
      EXPECT_LE(c.coverage, 1.0f);
    }
  }
}

TEST(Lighting, LightChangeChangesIrradianceSkyAndClouds) {
  const Lighting lighting = LoadPreset("light_change");
  float lo = 1e9f, hi = 0.0f, sky_lo = 1e9f, sky_hi = 0.0f, cov_lo = 2.0f, cov_hi = -1.0f;
  for (double t = 0.0; t <= 60.0; t += 0.1) {
    const SunSky s = lighting.At(t);
    lo = std::min(lo, Luminance(s.sun_irradiance));
    hi = std::max(hi, Luminance(s.sun_irradiance));
    sky_lo = std::min(sky_lo, Luminance(s.sky_zenith));
    sky_hi = std::max(sky_hi, Luminance(s.sky_zenith));
    cov_lo = std::min(cov_lo, lighting.CloudsAt(t).coverage);
    cov_hi = std::max(cov_hi, lighting.CloudsAt(t).coverage);
  }
  EXPECT_GT(hi / lo, 3.0);  // the cloud bank takes the sun down to 30 %
  EXPECT_GT(sky_hi / sky_lo, 1.1);
  EXPECT_GT(cov_hi - cov_lo, 0.1);
  // The step: well inside the cloud bank the level is 0.3 x the fluctuation.
  const double variation = lighting.options().light_change.sun_variation;
  const double in_bank = lighting.SunLevelAt(28.0);
  EXPECT_GT(in_bank, 0.3 * std::exp(-4.0 * variation));
  EXPECT_LT(in_bank, 0.3 * std::exp(4.0 * variation));
  // The smooth part is smooth: no jumps between 30 fps frames outside steps.
  for (double t = 0.0; t < 17.0; t += 1.0 / 30) {
    EXPECT_LT(
        std::abs(std::log(lighting.SunLevelAt(t + 1.0 / 30) / lighting.SunLevelAt(t))),
        0.05)
        << t;
  }
  // Cloud shadows drift with the wind.
  const Eigen::Vector2f drift =
      lighting.CloudsAt(60.0).offset_m - lighting.CloudsAt(0.0).offset_m;
  EXPECT_NEAR(drift.x(), 1.8f * 60.0f, 1e-3);
  EXPECT_NEAR(drift.y(), 0.8f * 60.0f, 1e-3);
  EXPECT_FLOAT_EQ(lighting.CloudsAt(10.0).scale_m, 30.0f);
  EXPECT_FLOAT_EQ(lighting.CloudsAt(10.0).opacity, 0.75f);
}

TEST(Lighting, SunSkyCarriesTheCloudShadows) {
  const Lighting lighting = LoadPreset("light_change");
  for (double t : {0.0, 7.5, 33.0}) {
    const SunSky s = lighting.At(t);
    const CloudState expected = lighting.CloudsAt(t);
    EXPECT_EQ(s.cloud_coverage, expected.coverage);
    EXPECT_EQ(s.cloud_scale_m, expected.scale_m);
    EXPECT_EQ(s.cloud_offset_m, expected.offset_m);
    EXPECT_EQ(s.cloud_opacity, expected.opacity);
  }
  EXPECT_NE(lighting.At(0.0).cloud_offset_m, lighting.At(10.0).cloud_offset_m);
}

TEST(Lighting, SameSeedSameLightOtherSeedOtherLight) {
  for (const char* name : {"light_change", "flashes"}) {
    const Lighting a = LoadPreset(name, 7), b = LoadPreset(name, 7),
                   c = LoadPreset(name, 8);
    int differ = 0;
    // Backwards through time on one copy: the result must not depend on order.
    for (double t = 60.0; t >= 0.0; t -= 0.05) {
      EXPECT_TRUE(SameSunSky(a.At(t), b.At(t))) << name << " t " << t;
      EXPECT_EQ(a.CloudsAt(t).coverage, b.CloudsAt(t).coverage);
      if (!SameSunSky(a.At(t), c.At(t))) ++differ;
    }
    EXPECT_GT(differ, 10) << name;
  }
}

TEST(Lighting, NormalIsSteadyAndFollowsTheClock) {
  const Lighting lighting = LoadPreset("normal");
  const GeodeticAnchor anchor;
  const SolarPosition p =
      ComputeSolarPosition(JulianDayFromLocal({2021, 10, 15, 14, 31, 0.0}, 8.0),
                           anchor.latitude_deg, anchor.longitude_deg);
  const SunSky s = lighting.At(60.0);
  EXPECT_NEAR(SunAzimuthDeg(s), p.azimuth_deg, 1e-6);
  EXPECT_NEAR(s.SunElevationDeg(), p.elevation_deg, 1e-6);
  // South-west and well up, as the preset's comment says.
  EXPECT_NEAR(p.azimuth_deg, 225.0, 15.0);
  EXPECT_NEAR(p.elevation_deg, 38.0, 5.0);
  // Steady: the irradiance changes only through the slow sun motion.
  EXPECT_NEAR(Luminance(lighting.At(0.0).sun_irradiance) / Luminance(s.sun_irradiance),
              1.0, 2e-3);
  EXPECT_EQ(lighting.SunLevelAt(33.0), 1.0);
  EXPECT_EQ(lighting.CloudsAt(33.0).coverage, 0.0f);
}

TEST(Lighting, AgainstSunPutsTheSunOnTheLookDirection) {
  const Lighting lighting = LoadPreset("against_sun");
  const Lighting::AgainstSunOptions& a = lighting.options().against_sun;
  EXPECT_DOUBLE_EQ(a.look_azimuth_deg, 90.0);  // the handheld plan looks east
  const SunSky s = lighting.At(12.0);
  EXPECT_NEAR(SunAzimuthDeg(s), 90.0 + a.azimuth_offset_deg, 1e-9);
  EXPECT_NEAR(s.SunElevationDeg(), a.elevation_deg, 1e-9);
  // A camera looking east, level: the sun is inside the frame of a 94 deg
  // (diagonal) camera, within 30 deg of the optical axis.
  const SunInView v = SunRelativeToLook(s, Eigen::Vector3d(1, 0, 0));
  const double expected_deg = std::acos(std::cos(a.elevation_deg * M_PI / 180) *
                                        std::cos(a.azimuth_offset_deg * M_PI / 180)) *
                              180 / M_PI;
  EXPECT_NEAR(v.angle_deg, expected_deg, 1e-9);
  EXPECT_LT(v.angle_deg, 30.0);
  EXPECT_NEAR(v.azimuth_offset_deg, a.azimuth_offset_deg, 1e-9);
  EXPECT_NEAR(v.elevation_offset_deg, a.elevation_deg, 1e-9);
  // Looking the other way the sun is behind.
  const SunInView back = SunRelativeToLook(s, Eigen::Vector3d(-1, 0, 0));
  EXPECT_NEAR(std::abs(back.azimuth_offset_deg), 180.0 - a.azimuth_offset_deg, 1e-9);
  EXPECT_NEAR(back.angle_deg, 180.0 - expected_deg, 1e-9);
  // Wrap-around of the azimuth offset: a sun at 350 deg seen looking at 10 deg.
  SunSky north;
  north.sun_direction = SunDirectionFromAzEl(350.0, 0.0);
  EXPECT_NEAR(
      SunRelativeToLook(north, SunDirectionFromAzEl(10.0, 0.0)).azimuth_offset_deg, -20.0,
      1e-9);
  // A lower sun is dimmer and redder than the same sun overhead.
  Lighting::Options high = lighting.options();
  high.against_sun.elevation_deg = 90.0;
  const SunSky overhead = Lighting(high, GeodeticAnchor{}).At(12.0);
  Lighting::Options low = lighting.options();
  low.against_sun.elevation_deg = 5.0;
  const SunSky near_horizon = Lighting(low, GeodeticAnchor{}).At(12.0);
  EXPECT_LT(Luminance(s.sun_irradiance), 0.95f * Luminance(overhead.sun_irradiance));
  EXPECT_LT(Luminance(near_horizon.sun_irradiance), 0.6f * Luminance(s.sun_irradiance));
  auto redness = [](const SunSky& k) {
    return k.sun_irradiance.x() / k.sun_irradiance.z();
  };
  EXPECT_GT(redness(s), 1.05f * redness(overhead));
  EXPECT_GT(redness(near_horizon), 1.5f * redness(s));
}

TEST(Lighting, FlashesAreBriefBrightAndSweepTheSun) {
  const Lighting lighting = LoadPreset("flashes");
  const Lighting::FlashOptions& f = lighting.options().flashes;
  const Eigen::Vector3d steady = SunDirectionFromAzEl(150.0, 35.0);
  int flashes = 0, lit_frames = 0;
  bool in_flash = false;
  double peak = 1.0, max_swing_deg = 0.0;
  const double dt = 0.005;
  for (double t = 0.0; t < 60.0; t += dt) {
    const double level = lighting.SunLevelAt(t);
    const SunSky s = lighting.At(t);
    const double swing =
        std::acos(std::clamp(s.sun_direction.dot(steady), -1.0, 1.0)) * 180.0 / M_PI;
    if (t < f.start_s) {
      EXPECT_EQ(level, 1.0);
    }
    if (level > 1.0) {
      ++lit_frames;
      if (!in_flash) ++flashes;
    } else {
      EXPECT_LT(swing, 1e-6) << t;  // between flashes the sun is where it was
    }
    in_flash = level > 1.0;
    peak = std::max(peak, level);
    max_swing_deg = std::max(max_swing_deg, swing);
  }
  // 29.5 slots of 2 s after start_s, 80 % of them with a flash.
  EXPECT_GE(flashes, 15);
  EXPECT_LE(flashes, 30);
  EXPECT_NEAR(lit_frames * dt, flashes * f.duration_s, 2.0 * flashes * dt);
  EXPECT_GT(peak, 0.5 * f.gain);
  EXPECT_LE(peak, f.gain + 1e-9);
  EXPECT_GT(max_swing_deg, 0.4 * f.sweep_deg);
  EXPECT_LE(max_swing_deg, f.sweep_deg + 1e-6);
}

TEST(Lighting, StepsRampSmoothlyBetweenLevels) {
  Lighting::Options o;
  o.profile = LightingProfile::kLightChange;
  o.light_change.sun_variation = 0.0;
  o.light_change.sky_variation = 0.0;
  o.light_change.steps = {{10.0, 0.5, 2.0}, {20.0, 2.0, 0.0}};
  const Lighting lighting(o, GeodeticAnchor{});
  EXPECT_DOUBLE_EQ(lighting.SunLevelAt(5.0), 1.0);
  EXPECT_DOUBLE_EQ(lighting.SunLevelAt(11.0), 0.75);  // half way through the ramp
  EXPECT_DOUBLE_EQ(lighting.SunLevelAt(15.0), 0.5);
  EXPECT_DOUBLE_EQ(lighting.SunLevelAt(20.5), 2.0);  // ramp_s 0: a hard step
  // The sky greys while the sun is down and is back to colour when it is up.
  const SunSky down = lighting.At(15.0), up = lighting.At(5.0);
  const float sat_down = down.sky_zenith.maxCoeff() - down.sky_zenith.minCoeff();
  const float sat_up = up.sky_zenith.maxCoeff() - up.sky_zenith.minCoeff();
  EXPECT_LT(sat_down, 0.8f * sat_up);
}

TEST(Lighting, SunSetBelowTheHorizonGivesNoDirectLight) {
  Lighting::Options o;
  o.sun.elevation_deg = -5.0;
  EXPECT_EQ(Lighting(o, GeodeticAnchor{}).At(0.0).sun_irradiance.maxCoeff(), 0.0f);
  o.sun.elevation_deg = 0.0;  // half the disc up
  o.sun.extinction = false;
  EXPECT_NEAR(Lighting(o, GeodeticAnchor{}).At(0.0).sun_irradiance.x(), 0.5 * M_PI, 1e-5);
}

TEST(Lighting, BadOptionsThrowNamingTheField) {
  Lighting::Options o;
  o.clouds.coverage = 1.5;
  o.file = "mine.yaml";
  try {
    Lighting lighting(o, GeodeticAnchor{});
    FAIL() << "no InputError";
  } catch (const slam::InputError& e) {
    EXPECT_EQ(e.where().field, "clouds.coverage");
    EXPECT_EQ(e.where().file, "mine.yaml");
  }
  o = Lighting::Options();
  o.light_change.steps = {{10.0, 0.5, 2.0}, {11.0, 1.0, 1.0}};  // overlaps the ramp
  EXPECT_FALSE(o.Check());
}

TEST(LightingRecord, RowMatchesHeader) {
  const Lighting lighting = LoadPreset("against_sun");
  const SunSky s = lighting.At(3.0);
  LightingRecord r = MakeLightingRecord(3.0, s, 0.25);
  EXPECT_NEAR(r.sun_azimuth_deg, 100.0, 1e-9);
  EXPECT_NEAR(r.sun_elevation_deg, 22.0, 1e-9);
  EXPECT_NEAR(r.sun_luminance, Luminance(s.sun_irradiance), 1e-5);
  const std::string header = LightingRecord::CsvHeader(), row = r.CsvRow();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            std::count(row.begin(), row.end(), ','));
  EXPECT_EQ(row.substr(0, 9), "3,100,22,");
}

TEST(LightingRecord, CsvRoundTripsAndBadRowsNameTheirPlace) {
  const Lighting lighting = LoadPreset("against_sun");
  std::vector<LightingRecord> records;
  for (int k = 0; k < 3; ++k) {
    records.push_back(MakeLightingRecord(k * 0.05, lighting.At(k * 0.05), 0.25));
    records.back().sun_angle_deg = 30.0 + k;
    records.back().saturated_fraction = 0.125 * k;
    records.back().glint_fraction = 0.001;
  }
  const std::vector<LightingRecord> back =
      ParseLightingCsv(LightingCsv(records), "l.csv");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_DOUBLE_EQ(back[2].t_s, 0.1);
  EXPECT_DOUBLE_EQ(back[2].sun_angle_deg, 32.0);
  EXPECT_DOUBLE_EQ(back[2].saturated_fraction, 0.25);
  EXPECT_DOUBLE_EQ(back[1].glint_fraction, 0.001);
  EXPECT_NEAR(back[0].sun_luminance, records[0].sun_luminance,
              1e-5 * records[0].sun_luminance);
  const std::string header = LightingRecord::CsvHeader() + "\n";
  try {
    ParseLightingCsv(header + "0,1,2,3,4,5,6,7,8,x\n", "l.csv");
    FAIL() << "a bad number was accepted";
  } catch (const slam::InputError& e) {
    EXPECT_EQ(e.where().file, "l.csv");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().field, "glint_fraction");
  }
  EXPECT_THROW(ParseLightingCsv(header + "0,1,2\n", "l.csv"), slam::InputError);
  EXPECT_THROW(ParseLightingCsv("t_s,sun\n", "l.csv"), slam::InputError);
  EXPECT_THROW(ParseLightingCsv("", "l.csv"), slam::InputError);
}

}  // namespace
}  // namespace ptisim::sim
