#include "sim/lighting/solar_position.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include <gtest/gtest.h>

namespace ptisim::sim {
namespace {

// Highest elevation over a UTC day at a site, and the UTC minute it happens.
std::pair<double, int> DailyMaximum(int year, int month, int day, double lat,
                                    double lon) {
  SolarPositionOptions no_refraction;
  no_refraction.refraction = false;
  double best = -100.0;
  int best_minute = 0;
  for (int minute = 0; minute < 24 * 60; ++minute) {
    const double jd = JulianDay({year, month, day, minute / 60, minute % 60, 0.0});
    const double el = ComputeSolarPosition(jd, lat, lon, no_refraction).elevation_deg;
    if (el > best) {
      best = el;
      best_minute = minute;
    }
  }
  return {best, best_minute};
}

TEST(JulianDay, MatchesMeeusExamples) {
  // J2000.0 and Meeus Example 7.a (1957 Oct 4.81, launch of Sputnik 1).
  EXPECT_DOUBLE_EQ(JulianDay({2000, 1, 1, 12, 0, 0.0}), 2451545.0);
  EXPECT_NEAR(JulianDay({1957, 10, 4, 19, 26, 24.0}), 2436116.31, 1e-6);
  // January and February go through the month-13/14 branch.
  EXPECT_DOUBLE_EQ(
      JulianDay({2000, 2, 29, 0, 0, 0.0}) - JulianDay({2000, 2, 28, 0, 0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(
      JulianDay({2001, 3, 1, 0, 0, 0.0}) - JulianDay({2001, 2, 28, 0, 0, 0.0}), 1.0);
  // A zone 8 h ahead of UTC: local 08:00 is 00:00 UTC.
  EXPECT_DOUBLE_EQ(JulianDayFromLocal({2021, 6, 1, 8, 0, 0.0}, 8.0),
                   JulianDay({2021, 6, 1, 0, 0, 0.0}));
}

TEST(JulianDay, ValidatesDates) {
  EXPECT_TRUE(IsValidDate(2024, 2, 29));
  EXPECT_FALSE(IsValidDate(2023, 2, 29));
  EXPECT_FALSE(IsValidDate(1900, 2, 29));
  EXPECT_TRUE(IsValidDate(2000, 2, 29));
  EXPECT_FALSE(IsValidDate(2021, 4, 31));
  EXPECT_FALSE(IsValidDate(2021, 13, 1));
  EXPECT_FALSE(IsValidDate(2021, 1, 0));
}

TEST(SolarPosition, MeeusExample25aEquatorialCoordinates) {
  // Meeus, Astronomical Algorithms, Example 25.a (1992 Oct 13.0 TD):
  // alpha = 198.38083 deg, delta = -7.78507 deg; Example 28.b gives the
  // equation of time E = 13m 42.7s (Smart's formula).
  const SolarPosition p = ComputeSolarPosition(2448908.5, 0.0, 0.0);
  EXPECT_NEAR(p.right_ascension_deg, 198.38083, 2e-3);
  EXPECT_NEAR(p.declination_deg, -7.78507, 2e-3);
  EXPECT_NEAR(p.equation_of_time_min, 13.0 + 42.7 / 60.0, 0.02);
}

TEST(SolarPosition, MatchesSpaPaperExample) {
  // Reda & Andreas, "Solar Position Algorithm for Solar Radiation
  // Applications" (NREL/TP-560-34302), example: 2003-10-17 12:30:30 local
  // time, UTC-7, 39.742476 N, 105.1786 W, 820 hPa, 11 deg C:
  // topocentric zenith 50.11162 deg, azimuth 194.34024 deg.
  const double jd = JulianDayFromLocal({2003, 10, 17, 12, 30, 30.0}, -7.0);
  SolarPositionOptions options;
  options.pressure_hpa = 820.0;
  options.temperature_c = 11.0;
  const SolarPosition p = ComputeSolarPosition(jd, 39.742476, -105.1786, options);
  std::printf("SPA example: zenith %.5f (reference 50.11162), azimuth %.5f (194.34024)\n",
              p.zenith_deg, p.azimuth_deg);
  EXPECT_NEAR(p.zenith_deg, 50.11162, 0.1);
  EXPECT_NEAR(p.azimuth_deg, 194.34024, 0.1);
  EXPECT_NEAR(p.elevation_deg + p.zenith_deg, 90.0, 1e-12);
  // The low-precision algorithm is in fact much closer than 0.1 deg.
  EXPECT_NEAR(p.zenith_deg, 50.11162, 0.02);
  EXPECT_NEAR(p.azimuth_deg, 194.34024, 0.02);
}

TEST(SolarPosition, EquinoxNoonAtTheEquatorIsOverhead) {
  // March equinox 2024 (03:06 UTC on 20 March): at the equator the sun
  // passes within a fraction of a degree of the zenith at apparent noon,
  // which at longitude 0 falls near 12:07 UTC (equation of time ~ -7.5 min).
  const auto [max_el, minute] = DailyMaximum(2024, 3, 20, 0.0, 0.0);
  EXPECT_GT(max_el, 89.5);
  EXPECT_NEAR(minute, 12 * 60 + 7, 3);
}

TEST(SolarPosition, PolarNightStaysBelowTheHorizon) {
  // December solstice 2023 at 80 N: the noon sun is 90 - 80 - 23.44 deg, i.e.
  // 13.44 deg below the horizon, due south, and never rises that day.
  const auto [max_el, minute] = DailyMaximum(2023, 12, 22, 80.0, 0.0);
  EXPECT_NEAR(max_el, 90.0 - 80.0 - 23.436, 0.1);
  const SolarPosition noon = ComputeSolarPosition(
      JulianDay({2023, 12, 22, minute / 60, minute % 60, 0.0}), 80.0, 0.0);
  EXPECT_LT(noon.elevation_deg, 0.0);
  EXPECT_NEAR(noon.azimuth_deg, 180.0, 1.0);
  EXPECT_DOUBLE_EQ(noon.refraction_deg, 0.0);  // no refraction that far down
}

TEST(SolarPosition, SouthernSummerNoonSunIsInTheNorth) {
  // Sydney (33.87 S, 151.21 E) at the December solstice: noon elevation
  // 90 - (33.87 - 23.44) = 79.57 deg, with the sun due north.
  const auto [max_el, minute] = DailyMaximum(2023, 12, 22, -33.87, 151.21);
  EXPECT_NEAR(max_el, 90.0 - (33.87 - 23.436), 0.1);
  const SolarPosition noon = ComputeSolarPosition(
      JulianDay({2023, 12, 22, minute / 60, minute % 60, 0.0}), -33.87, 151.21);
  const double from_north = std::min(noon.azimuth_deg, 360.0 - noon.azimuth_deg);
  EXPECT_LT(from_north, 2.0);
}

TEST(SolarPosition, MorningSunIsInTheEastEveningInTheWest) {
  // Equinox at Wuhan (the default anchor), UTC+8: apparent noon ~12:15 local.
  const double lat = 30.5284, lon = 114.3566;
  const SolarPosition morning =
      ComputeSolarPosition(JulianDayFromLocal({2021, 9, 23, 7, 30, 0.0}, 8.0), lat, lon);
  const SolarPosition evening =
      ComputeSolarPosition(JulianDayFromLocal({2021, 9, 23, 17, 0, 0.0}, 8.0), lat, lon);
  EXPECT_GT(morning.elevation_deg, 0.0);
  EXPECT_NEAR(morning.azimuth_deg, 95.0, 10.0);
  EXPECT_LT(morning.hour_angle_deg, 0.0);
  EXPECT_GT(evening.elevation_deg, 0.0);
  EXPECT_NEAR(evening.azimuth_deg, 262.0, 10.0);
  EXPECT_GT(evening.hour_angle_deg, 0.0);
}

TEST(SolarPosition, RefractionLiftsTheLowSun) {
  // Saemundsson: ~29 arcmin at true elevation 0 (34' at apparent 0), ~1' at
  // 45 deg, none at the zenith; scales with pressure.
  EXPECT_NEAR(RefractionDeg(0.0), 29.0 / 60.0, 0.02);
  EXPECT_NEAR(RefractionDeg(45.0), 1.0 / 60.0, 0.002);
  EXPECT_NEAR(RefractionDeg(90.0), 0.0, 1e-5);
  EXPECT_NEAR(RefractionDeg(10.0, 505.0), 0.5 * RefractionDeg(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(RefractionDeg(-5.0), 0.0);
  // Continuous where the taper starts.
  EXPECT_NEAR(RefractionDeg(-1.0 - 1e-9), RefractionDeg(-1.0), 1e-6);

  const double jd = JulianDayFromLocal({2021, 9, 23, 7, 0, 0.0}, 8.0);
  SolarPositionOptions off;
  off.refraction = false;
  const SolarPosition with = ComputeSolarPosition(jd, 30.5284, 114.3566);
  const SolarPosition without = ComputeSolarPosition(jd, 30.5284, 114.3566, off);
  EXPECT_GT(with.elevation_deg, without.elevation_deg);
  EXPECT_NEAR(with.elevation_deg - without.elevation_deg, with.refraction_deg, 1e-12);
  EXPECT_DOUBLE_EQ(with.azimuth_deg, without.azimuth_deg);
}

}  // namespace
}  // namespace ptisim::sim
