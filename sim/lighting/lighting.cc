#include "sim/lighting/lighting.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "slam/core/angles.h"
#include "slam/core/error.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

constexpr uint64_t kLightingStream = 0x6c69676874ULL;  // "light": lighting's sub-seed

// Counter channels of the seeded noise (one independent stream each).
enum NoiseChannel : uint64_t {
  kSunNoise = 1,
  kSkyNoise = 2,
  kCoverageNoise = 3,
  kFlashPresent = 10,
  kFlashStart = 11,
  kFlashStrength = 12,
  kFlashDirection = 13,
};

double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Value noise with unit-variance knots at the integers and a quintic fade
// between them (C2); random access in x, so t can be sampled in any order.
double ValueNoise(uint64_t seed, uint64_t channel, double x) {
  const double i = std::floor(x), f = x - i;
  auto knot = [&](double k) {
    const uint64_t key = static_cast<uint64_t>(static_cast<int64_t>(k));
    return std::sqrt(3.0) * (2.0 * slam::HashUniform(seed, channel, key) - 1.0);
  };
  const double w = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
  return knot(i) + w * (knot(i + 1) - knot(i));
}

// Two octaves of value noise, rescaled to about unit standard deviation.
double SmoothNoise(uint64_t seed, uint64_t channel, double x) {
  return 1.2 * (ValueNoise(seed, channel, x) +
                0.5 * ValueNoise(seed, channel + 100, 2.0 * x + 0.37));
}

// Air mass of a sun at true elevation h (Kasten & Young 1989), 1 at the zenith,
// about 38 at the horizon.
double AirMass(double elevation_deg) {
  const double h = std::max(elevation_deg, 0.0);
  return 1.0 / (std::sin(h * kDegToRad) + 0.50572 * std::pow(h + 6.07995, -1.6364));
}

// Fraction of the sun's direct light that reaches the ground relative to a
// zenith sun, per channel: Beer-Lambert with clear-air optical depths
// (Rayleigh + light aerosol) of about 0.10 / 0.14 / 0.24 in R / G / B.
Eigen::Vector3f Extinction(double elevation_deg) {
  const double excess = AirMass(elevation_deg) - 1.0;
  return {static_cast<float>(std::exp(-0.10 * excess)),
          static_cast<float>(std::exp(-0.14 * excess)),
          static_cast<float>(std::exp(-0.24 * excess))};
}

// Moves `colour` towards its own luminance (grey) by `amount` in [0, 1].
Eigen::Vector3f Desaturate(const Eigen::Vector3f& colour, float amount) {
  return (1.0f - amount) * colour +
         amount * Eigen::Vector3f::Constant(Luminance<float>(colour));
}

bool NonNegative3(const Eigen::Vector3f& v) { return v.allFinite() && v.minCoeff() >= 0; }

// "field: rule" of the first option out of range, empty when all are fine.
std::string FirstProblem(const Lighting::Options& o) {
  auto in = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  const Lighting::SunOptions& s = o.sun;
  const Lighting::LightChangeOptions& lc = o.light_change;
  const Lighting::FlashOptions& f = o.flashes;
  const CivilDateTime& lt = s.local_time;
  const std::pair<bool, const char*> rules[] = {
      {in(s.azimuth_deg, -360, 360), "sun.azimuth_deg: must be in [-360, 360]"},
      {in(s.elevation_deg, -90, 90), "sun.elevation_deg: must be in [-90, 90]"},
      {IsValidDate(lt.year, lt.month, lt.day) && lt.year >= 1900 && lt.year <= 2100,
       "sun.date: must be a real date in 1900..2100"},
      {lt.hour >= 0 && lt.hour < 24 && lt.minute >= 0 && lt.minute < 60 &&
           in(lt.second, 0, 60) && lt.second < 60,
       "sun.local_time: must be a time of day HH:MM:SS"},
      {in(s.utc_offset_h, -14, 14), "sun.utc_offset_h: must be in [-14, 14]"},
      {in(s.irradiance, 0, 1000), "sun.irradiance: must be in [0, 1000]"},
      {NonNegative3(s.colour), "sun.colour: must be >= 0"},
      {in(s.angular_diameter_deg, 0.01, 20),
       "sun.angular_diameter_deg: must be in "
       "[0.01, 20]"},
      {NonNegative3(o.sky.zenith), "sky.zenith: must be >= 0"},
      {NonNegative3(o.sky.horizon), "sky.horizon: must be >= 0"},
      {NonNegative3(o.sky.ground), "sky.ground: must be >= 0"},
      {in(o.sky.aureole, 0, 100), "sky.aureole: must be in [0, 100]"},
      {in(o.sky.veiling_glare, 0, 1), "sky.veiling_glare: must be in [0, 1]"},
      {in(o.clouds.coverage, 0, 1), "clouds.coverage: must be in [0, 1]"},
      {in(o.clouds.scale_m, 0.1, 1e5), "clouds.scale_m: must be in [0.1, 1e5]"},
      {in(o.clouds.opacity, 0, 1), "clouds.opacity: must be in [0, 1]"},
      {o.clouds.wind_mps.allFinite() && o.clouds.wind_mps.norm() <= 100,
       "clouds.wind_mps: must be finite, <= 100 m/s"},
      {in(lc.period_s, 0.05, 1e5), "light_change.period_s: must be in [0.05, 1e5]"},
      {in(lc.sun_variation, 0, 5), "light_change.sun_variation: must be in [0, 5]"},
      {in(lc.sky_variation, 0, 5), "light_change.sky_variation: must be in [0, 5]"},
      {in(lc.coverage_variation, 0, 1),
       "light_change.coverage_variation: must be in [0, 1]"},
      {in(lc.overcast_desaturation, 0, 1),
       "light_change.overcast_desaturation: must be in [0, 1]"},
      {in(lc.sky_coupling, 0, 1), "light_change.sky_coupling: must be in [0, 1]"},
      {in(o.against_sun.look_azimuth_deg, -360, 360),
       "against_sun.look_azimuth_deg: must be in [-360, 360]"},
      {in(o.against_sun.azimuth_offset_deg, -180, 180),
       "against_sun.azimuth_offset_deg: must be in [-180, 180]"},
      {in(o.against_sun.elevation_deg, -10, 90),
       "against_sun.elevation_deg: must be in [-10, 90]"},
      {in(f.rate_hz, 1e-4, 100), "flashes.rate_hz: must be in [1e-4, 100]"},
      {in(f.probability, 0, 1), "flashes.probability: must be in [0, 1]"},
      {in(f.duration_s, 1e-3, 1e4) && f.duration_s * f.rate_hz <= 1.0,
       "flashes.duration_s: must be > 0 and <= 1 / rate_hz"},
      {in(f.gain, 1, 1000), "flashes.gain: must be in [1, 1000]"},
      {in(f.sweep_deg, 0, 45), "flashes.sweep_deg: must be in [0, 45]"},
      {std::isfinite(f.start_s), "flashes.start_s: must be finite"},
      {o.exposure.Check(), "exposure: out of range (see ExposureController::Options)"},
  };
  for (const auto& [ok, problem] : rules) {
    if (!ok) return problem;
  }
  double previous_end = -HUGE_VAL;
  for (const Lighting::Step& st : lc.steps) {
    if (!std::isfinite(st.time_s) || !in(st.level, 1e-3, 1e3) || !in(st.ramp_s, 0, 1e5))
      return "light_change.steps: time_s finite, level in [1e-3, 1e3], ramp_s >= 0";
    if (st.time_s < previous_end)
      return "light_change.steps: must be in time order, each after the previous ramp";
    previous_end = st.time_s + st.ramp_s;
  }
  return {};
}

// Sun level of the light_change steps at t_s (1 before the first step).
double StepLevel(const std::vector<Lighting::Step>& steps, double t_s) {
  double level = 1.0;
  for (const Lighting::Step& st : steps) {
    if (t_s <= st.time_s) break;
    const double x = st.ramp_s > 0 ? (t_s - st.time_s) / st.ramp_s : 1.0;
    level += (st.level - level) * Smoothstep(x);
    if (x < 1.0) break;
  }
  return level;
}

}  // namespace

std::string LightingProfileName(LightingProfile profile) {
  switch (profile) {
    case LightingProfile::kNormal:
      return "normal";
    case LightingProfile::kLightChange:
      return "light_change";
    case LightingProfile::kAgainstSun:
      return "against_sun";
    case LightingProfile::kFlashes:
      return "flashes";
  }
  return "normal";
}

bool Lighting::Options::Check() const { return FirstProblem(*this).empty(); }

Lighting::Lighting(const Options& options, const GeodeticAnchor& anchor)
    : options_(options), anchor_(anchor) {
  const std::string problem = FirstProblem(options_);
  if (!problem.empty()) {
    slam::InputLocation where;
    where.file = options_.file;
    where.field = problem.substr(0, problem.find(':'));
    throw slam::InputError(where, "bad lighting option " + problem);
  }
  julian_day_start_ =
      JulianDayFromLocal(options_.sun.local_time, options_.sun.utc_offset_h);
  seed_ = slam::HashCombine(options_.seed, kLightingStream);
}

Eigen::Vector2d Lighting::SunAzElAt(double t_s) const {
  if (options_.profile == LightingProfile::kAgainstSun) {
    const AgainstSunOptions& a = options_.against_sun;
    return {std::fmod(a.look_azimuth_deg + a.azimuth_offset_deg + 720.0, 360.0),
            a.elevation_deg};
  }
  if (!options_.sun.use_clock)
    return {options_.sun.azimuth_deg, options_.sun.elevation_deg};
  SolarPositionOptions so;
  so.refraction = options_.sun.refraction;
  const SolarPosition p = ComputeSolarPosition(
      julian_day_start_ + t_s / 86400.0, anchor_.latitude_deg, anchor_.longitude_deg, so);
  return {p.azimuth_deg, p.elevation_deg};
}

double Lighting::FlashPulse(double t_s, Eigen::Vector2d* sweep_deg) const {
  *sweep_deg = Eigen::Vector2d::Zero();
  const FlashOptions& f = options_.flashes;
  if (options_.profile != LightingProfile::kFlashes || t_s < f.start_s) return 0.0;
  // One candidate flash per slot of 1 / rate_hz, placed at a seeded time that
  // keeps it inside the slot: only the slot holding t_s can be active.
  const double slot_s = 1.0 / f.rate_hz;
  const double slot_f = std::floor((t_s - f.start_s) / slot_s);
  const uint64_t slot = static_cast<uint64_t>(static_cast<int64_t>(slot_f));
  if (slam::HashUniform(seed_, kFlashPresent, slot) >= f.probability) return 0.0;
  const double begin =
      f.start_s + slot_f * slot_s +
      slam::HashUniform(seed_, kFlashStart, slot) * (slot_s - f.duration_s);
  const double s = (t_s - begin) / f.duration_s;
  if (s < 0.0 || s > 1.0) return 0.0;
  // Raised cosine: smooth rise and fall, peak mid-flash.
  const double strength = 0.5 + 0.5 * slam::HashUniform(seed_, kFlashStrength, slot);
  const double pulse = strength * 0.5 * (1.0 - std::cos(2.0 * M_PI * s));
  const double phi = 2.0 * M_PI * slam::HashUniform(seed_, kFlashDirection, slot);
  *sweep_deg = f.sweep_deg * pulse * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  return pulse;
}

double Lighting::SunLevelAt(double t_s) const {
  switch (options_.profile) {
    case LightingProfile::kLightChange: {
      const LightChangeOptions& lc = options_.light_change;
      return StepLevel(lc.steps, t_s) *
             std::exp(lc.sun_variation *
                      SmoothNoise(seed_, kSunNoise, t_s / lc.period_s));
    }
    case LightingProfile::kFlashes: {
      Eigen::Vector2d sweep;
      return 1.0 + (options_.flashes.gain - 1.0) * FlashPulse(t_s, &sweep);
    }
    case LightingProfile::kNormal:
    case LightingProfile::kAgainstSun:
      break;
  }
  return 1.0;
}

CloudState Lighting::CloudsAt(double t_s) const {
  const CloudOptions& c = options_.clouds;
  double coverage = c.coverage;
  if (options_.profile == LightingProfile::kLightChange) {
    const LightChangeOptions& lc = options_.light_change;
    coverage +=
        lc.coverage_variation * SmoothNoise(seed_, kCoverageNoise, t_s / lc.period_s);
  }
  CloudState state;
  state.coverage = static_cast<float>(std::clamp(coverage, 0.0, 1.0));
  state.scale_m = static_cast<float>(c.scale_m);
  state.opacity = static_cast<float>(c.opacity);
  state.offset_m = (c.wind_mps * t_s).cast<float>();
  return state;
}

SunSky Lighting::At(double t_s) const {
  const SunOptions& sun = options_.sun;
  const SkyOptions& sky = options_.sky;
  SunSky out;

  Eigen::Vector2d az_el = SunAzElAt(t_s);
  Eigen::Vector2d sweep_deg;
  FlashPulse(t_s, &sweep_deg);
  // The flash sweep is an angular offset on the sky; divide the azimuth part
  // by cos(elevation) so it is the same angle at any height.
  az_el.x() += sweep_deg.x() / std::max(std::cos(az_el.y() * kDegToRad), 0.05);
  az_el.y() = std::clamp(az_el.y() + sweep_deg.y(), -90.0, 90.0);
  out.sun_direction = SunDirectionFromAzEl(az_el.x(), az_el.y());
  out.sun_angular_diameter_deg = sun.angular_diameter_deg;

  // Direct sun: nominal pi x irradiance x colour, the profile's level, air-mass
  // extinction, and the part of the disc above the horizon.
  const double radius_deg = 0.5 * sun.angular_diameter_deg;
  const double above =
      std::clamp((az_el.y() + radius_deg) / (2.0 * radius_deg), 0.0, 1.0);
  Eigen::Vector3f irradiance =
      static_cast<float>(M_PI * sun.irradiance * SunLevelAt(t_s) * above) * sun.colour;
  if (sun.extinction) irradiance = irradiance.cwiseProduct(Extinction(az_el.y()));
  out.sun_irradiance = irradiance;

  float sky_scale = 1.0f, grey = 0.0f;
  if (options_.profile == LightingProfile::kLightChange) {
    const LightChangeOptions& lc = options_.light_change;
    // The sky dims with the sun (a cloud in front of the sun usually shades
    // much of the sky too), less than proportionally, plus its own noise.
    sky_scale = static_cast<float>(
        std::pow(SunLevelAt(t_s), lc.sky_coupling) *
        std::exp(lc.sky_variation * SmoothNoise(seed_, kSkyNoise, t_s / lc.period_s)));
    // With the sun behind a cloud bank the sky turns grey.
    const double dim = std::clamp(1.0 - StepLevel(lc.steps, t_s), 0.0, 1.0);
    grey = static_cast<float>(lc.overcast_desaturation * dim);
  }
  out.sky_zenith = sky_scale * Desaturate(sky.zenith, grey);
  out.sky_horizon = sky_scale * Desaturate(sky.horizon, grey);
  out.ground_bounce = sky_scale * Desaturate(sky.ground, grey);
  out.aureole = sky.aureole;
  out.veiling_glare = sky.veiling_glare;
  const CloudState clouds = CloudsAt(t_s);
  out.cloud_coverage = clouds.coverage;
  out.cloud_scale_m = clouds.scale_m;
  out.cloud_offset_m = clouds.offset_m;
  out.cloud_opacity = clouds.opacity;
  return out;
}

double SunAzimuthDeg(const SunSky& sun_sky) {
  const Eigen::Vector3d& d = sun_sky.sun_direction;
  const double az = std::atan2(d.x(), d.y()) / kDegToRad;
  return az < 0.0 ? az + 360.0 : az;
}

SunInView SunRelativeToLook(const SunSky& sun_sky, const Eigen::Vector3d& look_world) {
  const Eigen::Vector3d sun = sun_sky.sun_direction.normalized();
  const Eigen::Vector3d look = look_world.normalized();
  SunInView v;
  v.angle_deg = std::acos(std::clamp(sun.dot(look), -1.0, 1.0)) / kDegToRad;
  const double look_az = std::atan2(look.x(), look.y()) / kDegToRad;
  double daz = SunAzimuthDeg(sun_sky) - look_az;
  daz = std::fmod(daz + 540.0, 360.0) - 180.0;  // wrap to [-180, 180)
  v.azimuth_offset_deg = daz == -180.0 ? 180.0 : daz;
  v.elevation_offset_deg =
      sun_sky.SunElevationDeg() - std::asin(std::clamp(look.z(), -1.0, 1.0)) / kDegToRad;
  return v;
}

}  // namespace ptisim::sim
