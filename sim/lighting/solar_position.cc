#include "sim/lighting/solar_position.h"

#include <algorithm>
#include <cmath>

#include "slam/core/angles.h"

namespace ptisim::sim {
namespace {

constexpr double kJ2000 = 2451545.0;  // Julian day of 2000-01-01 12:00 TT

double Wrap360(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0.0 ? w + 360.0 : w;
}

double SinDeg(double deg) { return std::sin(deg * kDegToRad); }
double CosDeg(double deg) { return std::cos(deg * kDegToRad); }

// Saemundsson's refraction (arcmin) at true elevation h, Meeus eq. 16.4 with
// the +0.0019279 that makes it vanish at the zenith.
double SaemundssonArcmin(double h_deg) {
  return 1.02 / std::tan((h_deg + 10.3 / (h_deg + 5.11)) * kDegToRad) + 0.0019279;
}

}  // namespace

bool IsValidDate(int year, int month, int day) {
  if (month < 1 || month > 12 || day < 1) return false;
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return day <= kDays[month - 1] + (month == 2 && leap ? 1 : 0);
}

double JulianDay(const CivilDateTime& dt) {
  // Meeus eq. 7.1: January and February count as months 13 and 14 of the
  // previous year; B is the Gregorian leap-year correction.
  int y = dt.year, m = dt.month;
  if (m <= 2) {
    y -= 1;
    m += 12;
  }
  const int a = static_cast<int>(std::floor(y / 100.0));
  const int b = 2 - a + static_cast<int>(std::floor(a / 4.0));
  const double day_fraction = (dt.hour + (dt.minute + dt.second / 60.0) / 60.0) / 24.0;
  return std::floor(365.25 * (y + 4716)) + std::floor(30.6001 * (m + 1)) + dt.day +
         day_fraction + b - 1524.5;
}

double JulianDayFromLocal(const CivilDateTime& local, double utc_offset_h) {
  return JulianDay(local) - utc_offset_h / 24.0;
}

double RefractionDeg(double elevation_deg, double pressure_hpa, double temperature_c) {
  // Meeus ch. 16: refraction scales with P / 1010 hPa and 283 K / T.
  const double scale = (pressure_hpa / 1010.0) * (283.0 / (273.0 + temperature_c));
  if (elevation_deg >= -1.0) return scale * SaemundssonArcmin(elevation_deg) / 60.0;
  // Below the horizon the sun is not seen; fade out rather than jump.
  const double taper = std::clamp((elevation_deg + 3.0) / 2.0, 0.0, 1.0);
  return taper * scale * SaemundssonArcmin(-1.0) / 60.0;
}

SolarPosition ComputeSolarPosition(double julian_day_ut, double latitude_deg,
                                   double longitude_deg,
                                   const SolarPositionOptions& options) {
  // Julian centuries from J2000; UT stands in for TT (Delta T ~ 70 s moves
  // the sun by 0.0008 deg).
  const double d = julian_day_ut - kJ2000;
  const double t = d / 36525.0;

  // Meeus ch. 25, low accuracy: geometric mean longitude, mean anomaly,
  // orbital eccentricity, equation of the centre.
  const double l0 = Wrap360(280.46646 + t * (36000.76983 + t * 0.0003032));
  const double m = 357.52911 + t * (35999.05029 - t * 0.0001537);
  const double e = 0.016708634 - t * (0.000042037 + t * 0.0000001267);
  const double c = SinDeg(m) * (1.914602 - t * (0.004817 + t * 0.000014)) +
                   SinDeg(2 * m) * (0.019993 - t * 0.000101) + SinDeg(3 * m) * 0.000289;
  // Apparent longitude: aberration and the main nutation term (node omega).
  const double omega = 125.04 - 1934.136 * t;
  const double lambda = l0 + c - 0.00569 - 0.00478 * SinDeg(omega);
  // Obliquity of the ecliptic (eq. 22.2) corrected for nutation (eq. 25.8).
  const double eps0 =
      23.0 +
      (26.0 + (21.448 - t * (46.8150 + t * (0.00059 - t * 0.001813))) / 60.0) / 60.0;
  const double eps = eps0 + 0.00256 * CosDeg(omega);

  SolarPosition p;
  // Equatorial coordinates, eqs. 25.6 and 25.7.
  p.right_ascension_deg =
      Wrap360(std::atan2(CosDeg(eps) * SinDeg(lambda), CosDeg(lambda)) / kDegToRad);
  const double dec = std::asin(SinDeg(eps) * SinDeg(lambda));
  p.declination_deg = dec / kDegToRad;

  // Equation of time, Smart's series (Meeus eq. 28.3), radians -> minutes.
  const double y = std::pow(std::tan(0.5 * eps * kDegToRad), 2);
  const double eot = y * SinDeg(2 * l0) - 2 * e * SinDeg(m) +
                     4 * e * y * SinDeg(m) * CosDeg(2 * l0) -
                     0.5 * y * y * SinDeg(4 * l0) - 1.25 * e * e * SinDeg(2 * m);
  p.equation_of_time_min = 4.0 * eot / kDegToRad;

  // Local hour angle from Greenwich mean sidereal time (eq. 12.4), east
  // longitude positive.
  const double gmst =
      280.46061837 + 360.98564736629 * d + t * t * (0.000387933 - t / 38710000.0);
  double h = Wrap360(gmst + longitude_deg - p.right_ascension_deg);
  if (h > 180.0) h -= 360.0;
  p.hour_angle_deg = h;

  // Horizontal coordinates (eqs. 13.5, 13.6); Meeus's azimuth counts from
  // south, +180 turns it to north-based.
  const double lat = latitude_deg * kDegToRad, ha = h * kDegToRad;
  const double sin_el =
      std::sin(lat) * std::sin(dec) + std::cos(lat) * std::cos(dec) * std::cos(ha);
  const double true_el = std::asin(std::clamp(sin_el, -1.0, 1.0)) / kDegToRad;
  const double az_south = std::atan2(
      std::sin(ha) * std::cos(dec),
      std::cos(ha) * std::sin(lat) * std::cos(dec) - std::sin(dec) * std::cos(lat));
  p.azimuth_deg = Wrap360(az_south / kDegToRad + 180.0);

  p.refraction_deg = options.refraction ? RefractionDeg(true_el, options.pressure_hpa,
                                                        options.temperature_c)
                                        : 0.0;
  p.elevation_deg = std::min(true_el + p.refraction_deg, 90.0);
  p.zenith_deg = 90.0 - p.elevation_deg;
  return p;
}

}  // namespace ptisim::sim
