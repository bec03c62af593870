// YAML reading of Lighting::Options. Each reader call declares its field
// (key, default, range, meaning); docs/configuration.md is generated from
// them.

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "sim/lighting/lighting.h"

namespace ptisim::sim {
namespace {

using slam::FieldDoc;
using slam::YamlMap;

// Example files that together reach every field, for DescribeLightingOptions:
// the sun by angles, then by the clock; the guarded cloud wind and a step.
constexpr const char* kExampleLightings[] = {
    "{clouds: {wind_mps: [1, 0]}, light_change: {steps: [{time_s: 1, level: 0.5}]}}",
    "{sun: {date: 2021-10-15, local_time: '10:30:00', utc_offset_h: 8}}",
};

// `v` as the double its shortest decimal reads as (0.6f: 0.6, not
// 0.6000000238), so the generated reference shows a float default as it is
// written; it converts back to `v` exactly.
double AsWritten(float v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::strtod(std::string(text, end).c_str(), nullptr);
}

// An RGB radiance or tint: three numbers >= 0.
Eigen::Vector3f ReadColour(const YamlMap& m, const std::string& key,
                           const Eigen::Vector3f& fallback, const FieldDoc& doc) {
  const Eigen::Vector3d written(AsWritten(fallback.x()), AsWritten(fallback.y()),
                                AsWritten(fallback.z()));
  const Eigen::Vector3d v = m.Vector3(key, written, doc);
  if (v.minCoeff() < 0.0 || v.maxCoeff() > 1e3)
    m.Fail(key, "values must be in [0, 1000]");
  return v.cast<float>();
}

// "YYYY-MM-DD" into local.year/month/day.
void ReadDate(const YamlMap& m, CivilDateTime* local) {
  const std::string text =
      m.String("date", FieldDoc("clock: local date at t = 0, YYYY-MM-DD (1900..2100)"));
  int consumed = 0;
  if (text.size() != 10 ||
      std::sscanf(text.c_str(), "%4d-%2d-%2d%n", &local->year, &local->month, &local->day,
                  &consumed) != 3 ||
      consumed != 10) {
    m.Fail("date", "expected YYYY-MM-DD, e.g. 2021-10-15, got '" + text + "'");
  }
  if (!IsValidDate(local->year, local->month, local->day) || local->year < 1900 ||
      local->year > 2100) {
    m.Fail("date", "'" + text + "' is not a date in 1900..2100");
  }
}

// "HH:MM:SS" (seconds may have a fraction) or "HH:MM" into local's time.
void ReadTime(const YamlMap& m, CivilDateTime* local) {
  const std::string text = m.String(
      "local_time",
      FieldDoc("clock: local time at t = 0, HH:MM:SS or HH:MM (quote it: \"14:30\")"));
  int consumed = 0;
  local->second = 0.0;
  const int n = std::sscanf(text.c_str(), "%2d:%2d%n:%lf%n", &local->hour, &local->minute,
                            &consumed, &local->second, &consumed);
  if (n < 2 || consumed != static_cast<int>(text.size()) || text.size() < 5 ||
      text[2] != ':') {
    m.Fail("local_time", "expected HH:MM:SS, e.g. 10:30:00, got '" + text + "'");
  }
  if (local->hour < 0 || local->hour > 23 || local->minute < 0 || local->minute > 59 ||
      !(local->second >= 0.0 && local->second < 60.0)) {
    m.Fail("local_time", "'" + text + "' is not a time of day 00:00:00..23:59:59");
  }
}

Lighting::SunOptions ReadSun(const YamlMap& m) {
  Lighting::SunOptions s;
  const bool angles = m.Has("azimuth_deg") || m.Has("elevation_deg");
  const bool clock = m.Has("date") || m.Has("local_time") || m.Has("utc_offset_h");
  if (angles && clock) {
    m.Fail(
        m.Has("date")         ? "date"
        : m.Has("local_time") ? "local_time"
                              : "utc_offset_h",
        "give the sun by azimuth_deg/elevation_deg or by date/local_time/utc_offset_h, "
        "not both");
  }
  s.azimuth_deg = m.Number("azimuth_deg", s.azimuth_deg, -360.0, 360.0,
                           "angles: clockwise from north");
  s.elevation_deg = m.Number("elevation_deg", s.elevation_deg, -90.0, 90.0,
                             "angles: above the horizon");
  if (clock) {
    s.use_clock = true;
    ReadDate(m, &s.local_time);
    ReadTime(m, &s.local_time);
    s.utc_offset_h = m.Number("utc_offset_h", -14.0, 14.0,
                              "clock: hours the local zone is ahead of UTC (China: 8)");
  }
  s.refraction = m.Bool("refraction", s.refraction,
                        "clock: add atmospheric refraction to the elevation");
  s.irradiance = m.Number("irradiance", s.irradiance, 0.0, 1000.0,
                          "sun strength at the zenith; 1: a white surface facing it has "
                          "radiance 1");
  s.colour = ReadColour(m, "colour", s.colour, "linear RGB tint of the sun");
  s.extinction = m.Bool("extinction", s.extinction,
                        "dim and redden the sun as the air mass grows (a low sun)");
  s.angular_diameter_deg = m.Number("angular_diameter_deg", s.angular_diameter_deg, 0.01,
                                    20.0, "size of the solar disc: how soft shadows are");
  m.Finish();
  return s;
}

Lighting::SkyOptions ReadSky(const YamlMap& m) {
  Lighting::SkyOptions s;
  s.zenith = ReadColour(m, "zenith", s.zenith, "sky radiance straight up, linear RGB");
  s.horizon = ReadColour(m, "horizon", s.horizon, "sky radiance at the horizon");
  s.ground = ReadColour(m, "ground", s.ground,
                        "radiance from below the horizon (ground bounce)");
  s.aureole = static_cast<float>(m.Number("aureole", AsWritten(s.aureole), 0.0, 100.0,
                                          "glow around the sun, x horizon radiance"));
  s.veiling_glare = static_cast<float>(
      m.Number("veiling_glare", AsWritten(s.veiling_glare), 0.0, 1.0,
               "lens veil with the sun near the view, x sun irradiance"));
  m.Finish();
  return s;
}

Lighting::CloudOptions ReadClouds(const YamlMap& m) {
  Lighting::CloudOptions c;
  c.coverage = m.Number("coverage", c.coverage, 0.0, 1.0,
                        "mean fraction of the ground in cloud shadow; 0: clear");
  c.scale_m =
      m.Number("scale_m", c.scale_m, 0.1, 1e5, "typical size of a cloud on the ground");
  c.opacity =
      m.Number("opacity", c.opacity, 0.0, 1.0, "fraction of sunlight a cloud blocks");
  if (m.Has("wind_mps")) {
    const std::string fallback_text = slam::NumbersText({c.wind_mps.x(), c.wind_mps.y()});
    const std::vector<double> w = m.Numbers(
        "wind_mps", {"drift of the cloud field [east, north]", fallback_text.c_str()});
    if (w.size() != 2) m.Fail("wind_mps", "expected two numbers [east, north], m/s");
    c.wind_mps = {w[0], w[1]};
    if (c.wind_mps.norm() > 100.0) m.Fail("wind_mps", "faster than 100 m/s");
  }
  m.Finish();
  return c;
}

Lighting::LightChangeOptions ReadLightChange(const YamlMap& m) {
  Lighting::LightChangeOptions lc;
  lc.period_s = m.Number("period_s", lc.period_s, 0.05, 1e5,
                         "correlation time of the fluctuations");
  lc.sun_variation =
      m.Number("sun_variation", lc.sun_variation, 0.0, 5.0,
               "sun fluctuation, log units (0.25: about 28 % at one sigma)");
  lc.sky_variation =
      m.Number("sky_variation", lc.sky_variation, 0.0, 5.0, "sky fluctuation, log units");
  lc.coverage_variation = m.Number("coverage_variation", lc.coverage_variation, 0.0, 1.0,
                                   "fluctuation of the cloud coverage, absolute");
  lc.overcast_desaturation =
      m.Number("overcast_desaturation", lc.overcast_desaturation, 0.0, 1.0,
               "how grey the sky turns as the step level goes to 0");
  lc.sky_coupling = m.Number(
      "sky_coupling", lc.sky_coupling, 0.0, 1.0,
      "exponent of the sky's following the sun's level (0: stays, 1: proportional)");
  double previous_end = -1e300;
  for (const YamlMap& sm :
       m.MapList("steps", "scheduled changes of the sun's level, in time order")) {
    Lighting::Step st;
    st.time_s = sm.Number("time_s", -1e9, 1e9, "when the change starts");
    st.level = sm.Number("level", 1e-3, 1e3,
                         "sun level afterwards, x nominal (1 before the first step)");
    st.ramp_s = sm.Number("ramp_s", st.ramp_s, 0.0, 1e5,
                          "smooth transition; 0: a hard step; ends before the next step");
    if (st.time_s < previous_end)
      sm.Fail("time_s", "steps must be in time order, each after the previous ramp ends");
    previous_end = st.time_s + st.ramp_s;
    sm.Finish();
    lc.steps.push_back(st);
  }
  m.Finish();
  return lc;
}

Lighting::AgainstSunOptions ReadAgainstSun(const YamlMap& m) {
  Lighting::AgainstSunOptions a;
  a.look_azimuth_deg = m.Number("look_azimuth_deg", a.look_azimuth_deg, -360.0, 360.0,
                                "the inspection's look direction, clockwise from north");
  a.azimuth_offset_deg =
      m.Number("azimuth_offset_deg", a.azimuth_offset_deg, -180.0, 180.0,
               "sun azimuth minus look azimuth (positive: to the right)");
  a.elevation_deg =
      m.Number("elevation_deg", a.elevation_deg, -10.0, 90.0, "sun elevation");
  m.Finish();
  return a;
}

Lighting::FlashOptions ReadFlashes(const YamlMap& m) {
  Lighting::FlashOptions f;
  f.rate_hz = m.Number("rate_hz", f.rate_hz, 1e-4, 100.0,
                       "slots per second (mean flash rate: rate_hz x probability)");
  f.probability = m.Number("probability", f.probability, 0.0, 1.0,
                           "chance that a slot holds a flash");
  f.duration_s = m.Number("duration_s", f.duration_s, 1e-3, 1e4,
                          "length of one flash, at most 1 / rate_hz");
  if (f.duration_s * f.rate_hz > 1.0)
    m.Fail("duration_s", "a flash must fit in its slot: duration_s <= 1 / rate_hz");
  f.gain = m.Number("gain", f.gain, 1.0, 1000.0, "peak sun irradiance, x nominal");
  f.sweep_deg = m.Number("sweep_deg", f.sweep_deg, 0.0, 45.0,
                         "peak swing of the sun's direction during a flash");
  f.start_s = m.Number("start_s", f.start_s, -1e9, 1e9, "no flashes before this time");
  m.Finish();
  return f;
}

ExposureController::Options ReadExposure(const YamlMap& m) {
  ExposureController::Options e;
  const std::string mode = m.Choice("mode", "auto", {"fixed", "auto"},
                                    "fixed gain, or auto: follow the meter with a lag");
  e.mode = mode == "fixed" ? ExposureController::Mode::kFixed
                           : ExposureController::Mode::kAuto;
  e.gain = m.Number("gain", e.gain, 1e-6, 1e6, "fixed: radiance-to-exposed gain");
  e.adaptation_s = m.Number("adaptation_s", e.adaptation_s, 0.0, 1e4,
                            "auto: time constant; 0 follows the meter at once");
  e.initial_gain = m.Number(
      "initial_gain", e.initial_gain, 0.0, 1e6,
      "auto: gain before the first frame; 0: settled on the first frame's meter");
  e.min_gain = m.Number("min_gain", e.min_gain, 1e-9, 1e9, "auto: lowest gain");
  e.max_gain = m.Number("max_gain", e.max_gain, 1e-9, 1e9, "auto: highest gain");
  if (e.max_gain < e.min_gain) m.Fail("max_gain", "must be >= min_gain");
  e.compensation_stops =
      m.Number("compensation_stops", e.compensation_stops, -10.0, 10.0,
               "auto: exposure compensation, stops (+1: twice as bright)");
  m.Finish();
  return e;
}

// The whole file from its root mapping.
Lighting::Options ReadOptions(const YamlMap& root) {
  Lighting::Options o;
  o.file = root.file();
  const std::string profile = root.Choice(
      "profile", "normal", {"normal", "light_change", "against_sun", "flashes"},
      "how the light changes with time (the blocks of the same name)");
  for (LightingProfile p : {LightingProfile::kNormal, LightingProfile::kLightChange,
                            LightingProfile::kAgainstSun, LightingProfile::kFlashes}) {
    if (LightingProfileName(p) == profile) o.profile = p;
  }
  // Blocks of other profiles are read (typos are still caught) but unused, so
  // `--set lighting.profile=...` works on any preset.
  o.sun = ReadSun(root.MapOrEmpty(
      "sun", "by angles or by the clock (date, local_time, utc_offset_h), not both"));
  o.sky = ReadSky(root.MapOrEmpty("sky", "sky dome radiance and lens veil"));
  o.clouds =
      ReadClouds(root.MapOrEmpty("clouds", "cloud shadows on the ground (any profile)"));
  o.light_change =
      ReadLightChange(root.MapOrEmpty("light_change", "used with profile: light_change"));
  o.against_sun =
      ReadAgainstSun(root.MapOrEmpty("against_sun", "used with profile: against_sun"));
  o.flashes = ReadFlashes(root.MapOrEmpty("flashes", "used with profile: flashes"));
  o.exposure = ReadExposure(root.MapOrEmpty("exposure", "the camera's exposure loop"));
  root.Finish();
  return o;
}

}  // namespace

Lighting::Options ParseLightingOptions(const std::string& text, const std::string& name,
                                       const std::vector<slam::YamlOverride>& overrides) {
  return ReadOptions(YamlMap::Parse(text, name, overrides, "lighting."));
}

Lighting::Options LoadLightingOptions(const std::string& path,
                                      const std::vector<slam::YamlOverride>& overrides) {
  return ReadOptions(YamlMap::Load(path, overrides, "lighting."));
}

slam::FieldLog DescribeLightingOptions() {
  std::vector<slam::FieldLog> logs;
  for (const char* text : kExampleLightings) {
    auto log = std::make_shared<slam::FieldLog>();
    ReadOptions(YamlMap::Describe(text, "<example lighting>", log));
    logs.push_back(*log);
  }
  return slam::MergeFieldLogs(logs);
}

}  // namespace ptisim::sim
