#pragma once
// Where the sun is in the sky for a UTC instant and a WGS84 position: the
// low-precision solar algorithm of J. Meeus, "Astronomical Algorithms" (2nd
// ed., 1998), chapters 7, 12, 16, 22, 25 and 28, as used by the NOAA solar
// calculator. About 0.01 deg from 1950 to 2050 (ignores Delta T, nutation in
// right ascension and the 9 arcsec solar parallax).

namespace ptisim::sim {

// A Gregorian calendar date and time of day; the time zone is the caller's.
struct CivilDateTime {
  int year = 2000;      // Gregorian year (astronomical numbering)
  int month = 1;        // 1..12
  int day = 1;          // 1..days in the month
  int hour = 12;        // 0..23
  int minute = 0;       // 0..59
  double second = 0.0;  // [0, 60)
};

// True when year/month/day is a real Gregorian date (leap years included).
bool IsValidDate(int year, int month, int day);

// Julian day (days since -4712-01-01 12:00) of a civil date and time, in the
// same time scale as the input (Meeus eq. 7.1).
double JulianDay(const CivilDateTime& date_time);

// Julian day in UT of a local civil time whose zone is `utc_offset_h` hours
// ahead of UTC (e.g. +8 for China, -7 for US Mountain Standard Time).
double JulianDayFromLocal(const CivilDateTime& local, double utc_offset_h);

struct SolarPositionOptions {
  bool refraction = true;       // add atmospheric refraction to the elevation
  double pressure_hpa = 1010;   // air pressure at the site, hPa (scales refraction)
  double temperature_c = 10.0;  // air temperature at the site, deg C (scales refraction)
};

struct SolarPosition {
  double azimuth_deg = 0.0;           // clockwise from true north, [0, 360)
  double elevation_deg = 0.0;         // above the horizon, deg (apparent if refracted)
  double zenith_deg = 90.0;           // 90 - elevation_deg, deg
  double refraction_deg = 0.0;        // refraction included in elevation_deg, deg
  double declination_deg = 0.0;       // apparent declination, deg
  double right_ascension_deg = 0.0;   // apparent right ascension, [0, 360) deg
  double hour_angle_deg = 0.0;        // local hour angle, (-180, 180] deg, 0 at noon
  double equation_of_time_min = 0.0;  // apparent minus mean solar time, minutes
};

// Sun position seen from latitude/longitude (deg north / deg east, WGS84) at
// `julian_day_ut` (from JulianDay of a UTC time).
SolarPosition ComputeSolarPosition(double julian_day_ut, double latitude_deg,
                                   double longitude_deg,
                                   const SolarPositionOptions& options = {});

// Refraction (deg) that lifts a body at true elevation `elevation_deg`
// (Saemundsson, Meeus eq. 16.4, zero at the zenith), scaled for pressure and
// temperature; tapers to zero from -1 to -3 deg, where the sun is not seen.
double RefractionDeg(double elevation_deg, double pressure_hpa = 1010,
                     double temperature_c = 10.0);

}  // namespace ptisim::sim
