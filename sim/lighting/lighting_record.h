#pragma once
// One row of a sequence's lighting.csv: what the sun, sky and camera exposure
// were for a frame, so that SLAM failures can be read against the light.

#include <string>
#include <vector>

#include "sim/render/frame.h"
#include "sim/render/sun_sky.h"

namespace ptisim::sim {

struct LightingRecord {
  double t_s = 0.0;                // frame time from the sequence start, s
  double sun_azimuth_deg = 0.0;    // clockwise from north, [0, 360) deg
  double sun_elevation_deg = 0.0;  // above the horizon, deg
  double sun_luminance = 0.0;      // Rec.709 luminance of sun_irradiance (pi = unit sun)
  double sky_luminance = 0.0;      // Rec.709 luminance of the zenith sky radiance
  double cloud_coverage = 0.0;     // fraction of ground in cloud shadow, [0, 1]
  double sun_angle_deg = -1.0;     // angle between optical axis and sun, deg; -1 unknown
  double exposure_gain = 1.0;      // radiance -> exposed units used for the frame
  double saturated_fraction = -1;  // image fraction clipped at the sensor; -1 unknown
  double glint_fraction = -1;      // image fraction in bright specular glints; -1 unknown

  // Column names, comma separated, no newline.
  static std::string CsvHeader();
  // The fields in CsvHeader's order, comma separated, no newline ('%.6g').
  std::string CsvRow() const;
};

// The record of a frame at `t_s` lit by `sun_sky` and exposed with
// `exposure_gain`; sun_angle_deg stays unknown (-1) unless the caller sets it
// (e.g. from SunRelativeToLook with the optical axis), and so do the image
// fractions (RecordImageFractions).
LightingRecord MakeLightingRecord(double t_s, const SunSky& sun_sky,
                                  double exposure_gain);

// Sets the record's saturated and glint fractions from the rendered frame's
// masks (0 for an empty mask).
void RecordImageFractions(const RenderedFrame& frame, LightingRecord* record);

// lighting.csv: the header line, then one row per record.
std::string LightingCsv(const std::vector<LightingRecord>& records);
// The records of lighting.csv text (`file` names it in errors): InputError
// naming the line and column of a wrong header, a short row or a bad number.
std::vector<LightingRecord> ParseLightingCsv(const std::string& text,
                                             const std::string& file);

}  // namespace ptisim::sim
