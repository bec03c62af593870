#include "sim/lighting/lighting_record.h"

#include <cstdio>

#include "sim/lighting/lighting.h"

namespace ptisim::sim {

std::string LightingRecord::CsvHeader() {
  return "t_s,sun_azimuth_deg,sun_elevation_deg,sun_luminance,sky_luminance,"
         "cloud_coverage,sun_angle_deg,exposure_gain";
}

std::string LightingRecord::CsvRow() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", t_s,
                sun_azimuth_deg, sun_elevation_deg, sun_luminance, sky_luminance,
                cloud_coverage, sun_angle_deg, exposure_gain);
  return buffer;
}

LightingRecord MakeLightingRecord(double t_s, const SunSky& sun_sky,
                                  double exposure_gain) {
  LightingRecord r;
  r.t_s = t_s;
  r.sun_azimuth_deg = SunAzimuthDeg(sun_sky);
  r.sun_elevation_deg = sun_sky.SunElevationDeg();
  r.sun_luminance = Luminance<double>(sun_sky.sun_irradiance);
  r.sky_luminance = Luminance<double>(sun_sky.sky_zenith);
  r.cloud_coverage = sun_sky.cloud_coverage;
  r.exposure_gain = exposure_gain;
  return r;
}

}  // namespace ptisim::sim
