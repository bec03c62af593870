#include "sim/lighting/lighting_record.h"

#include <cstdio>
#include <sstream>

#include <opencv2/core.hpp>

#include "slam/core/csv.h"
#include "slam/core/error.h"

#include "sim/lighting/lighting.h"

namespace ptisim::sim {

std::string LightingRecord::CsvHeader() {
  return "t_s,sun_azimuth_deg,sun_elevation_deg,sun_luminance,sky_luminance,"
         "cloud_coverage,sun_angle_deg,exposure_gain,saturated_fraction,glint_fraction";
}

std::string LightingRecord::CsvRow() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6f,%.6f", t_s, sun_azimuth_deg,
                sun_elevation_deg, sun_luminance, sky_luminance, cloud_coverage,
                sun_angle_deg, exposure_gain, saturated_fraction, glint_fraction);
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

namespace {

double Fraction(const cv::Mat& mask) {
  return mask.empty() ? 0.0 : cv::countNonZero(mask) / static_cast<double>(mask.total());
}

}  // namespace

void RecordImageFractions(const RenderedFrame& frame, LightingRecord* record) {
  record->saturated_fraction = Fraction(frame.saturated);
  record->glint_fraction = Fraction(frame.glint);
}

std::string LightingCsv(const std::vector<LightingRecord>& records) {
  std::string csv = LightingRecord::CsvHeader() + "\n";
  for (const LightingRecord& r : records) csv += r.CsvRow() + "\n";
  return csv;
}

std::vector<LightingRecord> ParseLightingCsv(const std::string& text,
                                             const std::string& file) {
  const std::vector<std::string> header =
      slam::SplitCsvFields(LightingRecord::CsvHeader());
  std::stringstream stream(text);
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  std::vector<LightingRecord> records;
  while (std::getline(stream, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = slam::SplitCsvFields(line);
    if (!header_seen) {
      for (size_t i = 0; i < header.size(); ++i) {
        if (i >= fields.size() || fields[i] != header[i])
          throw slam::InputError(
              slam::InputLocation{file, line_number, static_cast<int>(i) + 1, "header"},
              "expected column '" + header[i] + "'");
      }
      header_seen = true;
      continue;
    }
    if (fields.size() < header.size())
      throw slam::InputError(slam::InputLocation{file, line_number, 0, "row"},
                             "has " + std::to_string(fields.size()) +
                                 " fields, expected " + std::to_string(header.size()));
    std::vector<double> v(header.size());
    for (size_t i = 0; i < header.size(); ++i) {
      v[i] = slam::ParseCsvNumber(
          fields[i],
          slam::InputLocation{file, line_number, static_cast<int>(i) + 1, header[i]});
    }
    LightingRecord r;
    r.t_s = v[0];
    r.sun_azimuth_deg = v[1];
    r.sun_elevation_deg = v[2];
    r.sun_luminance = v[3];
    r.sky_luminance = v[4];
    r.cloud_coverage = v[5];
    r.sun_angle_deg = v[6];
    r.exposure_gain = v[7];
    r.saturated_fraction = v[8];
    r.glint_fraction = v[9];
    records.push_back(r);
  }
  if (!header_seen)
    throw slam::InputError(slam::InputLocation{file, 1, 0, "header"}, "empty file");
  return records;
}

}  // namespace ptisim::sim
