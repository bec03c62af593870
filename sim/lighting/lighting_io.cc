// YAML reading of Lighting::Options; every field is documented in
// scenes/lighting/README.md.

#include <cstdio>
#include <string>

#include "sim/lighting/lighting.h"

namespace ptisim::sim {
namespace {

using slam::YamlMap;

// An RGB radiance or tint: three numbers >= 0.
Eigen::Vector3f ReadColour(const YamlMap& m, const std::string& key,
                           const Eigen::Vector3f& fallback) {
  const Eigen::Vector3d v = m.Vector3(key, fallback.cast<double>());
  if (v.minCoeff() < 0.0 || v.maxCoeff() > 1e3)
    m.Fail(key, "values must be in [0, 1000]");
  return v.cast<float>();
}

// "YYYY-MM-DD" into local.year/month/day.
void ReadDate(const YamlMap& m, CivilDateTime* local) {
  const std::string text = m.String("date");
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
  const std::string text = m.String("local_time");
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
  s.azimuth_deg = m.Number("azimuth_deg", s.azimuth_deg, -360.0, 360.0);
  s.elevation_deg = m.Number("elevation_deg", s.elevation_deg, -90.0, 90.0);
  if (clock) {
    s.use_clock = true;
    ReadDate(m, &s.local_time);
    ReadTime(m, &s.local_time);
    s.utc_offset_h = m.Number("utc_offset_h", -14.0, 14.0);
  }
  s.refraction = m.Bool("refraction", s.refraction);
  s.irradiance = m.Number("irradiance", s.irradiance, 0.0, 1000.0);
  s.colour = ReadColour(m, "colour", s.colour);
  s.extinction = m.Bool("extinction", s.extinction);
  s.angular_diameter_deg =
      m.Number("angular_diameter_deg", s.angular_diameter_deg, 0.01, 20.0);
  m.Finish();
  return s;
}

Lighting::SkyOptions ReadSky(const YamlMap& m) {
  Lighting::SkyOptions s;
  s.zenith = ReadColour(m, "zenith", s.zenith);
  s.horizon = ReadColour(m, "horizon", s.horizon);
  s.ground = ReadColour(m, "ground", s.ground);
  s.aureole = static_cast<float>(m.Number("aureole", s.aureole, 0.0, 100.0));
  s.veiling_glare =
      static_cast<float>(m.Number("veiling_glare", s.veiling_glare, 0.0, 1.0));
  m.Finish();
  return s;
}

Lighting::CloudOptions ReadClouds(const YamlMap& m) {
  Lighting::CloudOptions c;
  c.coverage = m.Number("coverage", c.coverage, 0.0, 1.0);
  c.scale_m = m.Number("scale_m", c.scale_m, 0.1, 1e5);
  c.opacity = m.Number("opacity", c.opacity, 0.0, 1.0);
  if (m.Has("wind_mps")) {
    const std::vector<double> w = m.Numbers("wind_mps");
    if (w.size() != 2) m.Fail("wind_mps", "expected two numbers [east, north], m/s");
    c.wind_mps = {w[0], w[1]};
    if (c.wind_mps.norm() > 100.0) m.Fail("wind_mps", "faster than 100 m/s");
  }
  m.Finish();
  return c;
}

Lighting::LightChangeOptions ReadLightChange(const YamlMap& m) {
  Lighting::LightChangeOptions lc;
  lc.period_s = m.Number("period_s", lc.period_s, 0.05, 1e5);
  lc.sun_variation = m.Number("sun_variation", lc.sun_variation, 0.0, 5.0);
  lc.sky_variation = m.Number("sky_variation", lc.sky_variation, 0.0, 5.0);
  lc.coverage_variation = m.Number("coverage_variation", lc.coverage_variation, 0.0, 1.0);
  lc.overcast_desaturation =
      m.Number("overcast_desaturation", lc.overcast_desaturation, 0.0, 1.0);
  lc.sky_coupling = m.Number("sky_coupling", lc.sky_coupling, 0.0, 1.0);
  double previous_end = -1e300;
  for (const YamlMap& sm : m.MapList("steps")) {
    Lighting::Step st;
    st.time_s = sm.Number("time_s", -1e9, 1e9);
    st.level = sm.Number("level", 1e-3, 1e3);
    st.ramp_s = sm.Number("ramp_s", st.ramp_s, 0.0, 1e5);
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
  a.look_azimuth_deg = m.Number("look_azimuth_deg", a.look_azimuth_deg, -360.0, 360.0);
  a.azimuth_offset_deg =
      m.Number("azimuth_offset_deg", a.azimuth_offset_deg, -180.0, 180.0);
  a.elevation_deg = m.Number("elevation_deg", a.elevation_deg, -10.0, 90.0);
  m.Finish();
  return a;
}

Lighting::FlashOptions ReadFlashes(const YamlMap& m) {
  Lighting::FlashOptions f;
  f.rate_hz = m.Number("rate_hz", f.rate_hz, 1e-4, 100.0);
  f.probability = m.Number("probability", f.probability, 0.0, 1.0);
  f.duration_s = m.Number("duration_s", f.duration_s, 1e-3, 1e4);
  if (f.duration_s * f.rate_hz > 1.0)
    m.Fail("duration_s", "a flash must fit in its slot: duration_s <= 1 / rate_hz");
  f.gain = m.Number("gain", f.gain, 1.0, 1000.0);
  f.sweep_deg = m.Number("sweep_deg", f.sweep_deg, 0.0, 45.0);
  f.start_s = m.Number("start_s", f.start_s, -1e9, 1e9);
  m.Finish();
  return f;
}

ExposureController::Options ReadExposure(const YamlMap& m) {
  ExposureController::Options e;
  const std::string mode = m.Choice("mode", "auto", {"fixed", "auto"});
  e.mode = mode == "fixed" ? ExposureController::Mode::kFixed
                           : ExposureController::Mode::kAuto;
  e.gain = m.Number("gain", e.gain, 1e-6, 1e6);
  e.adaptation_s = m.Number("adaptation_s", e.adaptation_s, 0.0, 1e4);
  e.initial_gain = m.Number("initial_gain", e.initial_gain, 0.0, 1e6);
  e.min_gain = m.Number("min_gain", e.min_gain, 1e-9, 1e9);
  e.max_gain = m.Number("max_gain", e.max_gain, 1e-9, 1e9);
  if (e.max_gain < e.min_gain) m.Fail("max_gain", "must be >= min_gain");
  e.compensation_stops =
      m.Number("compensation_stops", e.compensation_stops, -10.0, 10.0);
  m.Finish();
  return e;
}

// The whole file from its root mapping.
Lighting::Options ReadOptions(const YamlMap& root) {
  Lighting::Options o;
  o.file = root.file();
  const std::string profile = root.Choice(
      "profile", "normal", {"normal", "light_change", "against_sun", "flashes"});
  for (LightingProfile p : {LightingProfile::kNormal, LightingProfile::kLightChange,
                            LightingProfile::kAgainstSun, LightingProfile::kFlashes}) {
    if (LightingProfileName(p) == profile) o.profile = p;
  }
  // Blocks of other profiles are read (typos are still caught) but unused, so
  // `--set lighting.profile=...` works on any preset.
  o.sun = ReadSun(root.MapOrEmpty("sun"));
  o.sky = ReadSky(root.MapOrEmpty("sky"));
  o.clouds = ReadClouds(root.MapOrEmpty("clouds"));
  o.light_change = ReadLightChange(root.MapOrEmpty("light_change"));
  o.against_sun = ReadAgainstSun(root.MapOrEmpty("against_sun"));
  o.flashes = ReadFlashes(root.MapOrEmpty("flashes"));
  o.exposure = ReadExposure(root.MapOrEmpty("exposure"));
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

}  // namespace ptisim::sim
