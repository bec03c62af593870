#pragma once
// Time-varying lighting of an inspection sequence: gives the renderer's
// SunSky at any time t (seconds from the start of the sequence), and carries
// the camera's exposure settings. Every profile is a pure function of
// (options, anchor, seed, t): frames can be rendered in any order, on any
// number of threads, and come out the same. docs/configuration.md lists the
// file's fields (generated from the reader).
//
// Profiles:
//   normal       steady sun and sky (the sun still follows the clock when it
//                is set by date and time).
//   light_change smooth seeded fluctuation of sun and sky, scheduled steps
//                (the sun going behind a cloud and coming back), a cloud-shadow
//                field drifting with the wind and varying in coverage.
//   against_sun  the sun low and on the inspection's optical axis, for the
//                extreme scene of Table 5 (Section 4.5.1).
//   flashes      brief seeded glint events: the sun brightens and its
//                direction sweeps by a few degrees, so the specular lobes of
//                glazed insulators run across the discs and flash.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/lighting/exposure_controller.h"
#include "sim/lighting/solar_position.h"
#include "sim/render/sun_sky.h"
#include "sim/scene/scene.h"
#include "slam/core/yaml_reader.h"

namespace ptisim::sim {

// Rec. 709 relative luminance of linear RGB, computed in T (float for
// shading, double for the per-frame statistics).
template <typename T>
T Luminance(const Eigen::Vector3f& rgb) {
  return T(0.2126) * T(rgb.x()) + T(0.7152) * T(rgb.y()) + T(0.0722) * T(rgb.z());
}

enum class LightingProfile { kNormal, kLightChange, kAgainstSun, kFlashes };

// "normal", "light_change", "against_sun", "flashes".
std::string LightingProfileName(LightingProfile profile);

// Cloud shadows on the ground at one instant: the values At() writes into
// SunSky's cloud_* fields (the renderer draws the field).
struct CloudState {
  float coverage = 0.0f;                 // fraction of ground in cloud shadow, [0, 1]
  float scale_m = 40.0f;                 // typical cloud size on the ground, metres
  Eigen::Vector2f offset_m{0.0f, 0.0f};  // drift of the field (wind x time), metres
  float opacity = 0.8f;                  // fraction of sunlight a cloud blocks
};

class Lighting {
 public:
  // Where the sun is: by angles (default) or by the clock at the anchor.
  struct SunOptions {
    bool use_clock = false;       // true: date + local_time + utc_offset_h at the anchor
    double azimuth_deg = 120.0;   // angles: clockwise from north, deg
    double elevation_deg = 55.0;  // angles: above the horizon, deg
    CivilDateTime local_time{2021, 10, 15, 10, 30, 0.0};  // clock: local date and time
                                                          // at t = 0
    double utc_offset_h = 8.0;  // clock: hours the local zone is ahead of UTC
    bool refraction = true;     // clock: add atmospheric refraction
    double irradiance = 1.0;    // sun strength with the sun at the zenith (1: a
                                // white diffuse surface facing it has radiance 1)
    Eigen::Vector3f colour{1.0f, 0.97f, 0.92f};  // linear RGB tint of the sun
    bool extinction = true;              // dim and redden the sun with air mass (low sun)
    double angular_diameter_deg = 0.53;  // solar disc (softness of shadows), deg
  };

  // The sky dome and lens veil (SunSky's fields, steady part).
  struct SkyOptions {
    Eigen::Vector3f zenith{0.10f, 0.17f, 0.36f};   // sky radiance straight up, RGB
    Eigen::Vector3f horizon{0.38f, 0.43f, 0.50f};  // sky radiance at the horizon, RGB
    Eigen::Vector3f ground{0.12f, 0.11f, 0.10f};   // radiance from below the horizon
    float aureole = 0.6f;         // glow around the sun, x horizon radiance
    float veiling_glare = 0.02f;  // lens veil with the sun near the view, x sun
  };

  // Cloud shadows (any profile; light_change also varies the coverage).
  struct CloudOptions {
    double coverage = 0.0;  // mean fraction of ground in shadow, [0, 1]; 0 = clear
    double scale_m = 40.0;  // typical cloud size on the ground, metres
    double opacity = 0.8;   // fraction of sunlight a cloud blocks, [0, 1]
    Eigen::Vector2d wind_mps{1.5, 0.5};  // drift of the cloud field (east, north), m/s
  };

  // A scheduled change of the sun's level (light_change).
  struct Step {
    double time_s = 0.0;  // when the change starts, s from the sequence start
    double level = 1.0;   // sun irradiance afterwards, x nominal (> 0)
    double ramp_s = 1.0;  // duration of the smooth transition, s
  };

  // light_change: seeded smooth fluctuations plus steps.
  struct LightChangeOptions {
    double period_s = 6.0;             // correlation time of the fluctuations, s
    double sun_variation = 0.25;       // sun irradiance fluctuation, log units (~1 sigma)
    double sky_variation = 0.10;       // sky radiance fluctuation, log units
    double coverage_variation = 0.15;  // cloud coverage fluctuation (absolute, ~1 sigma)
    double overcast_desaturation = 0.6;  // sky greying when the sun level drops to 0
    double sky_coupling = 0.5;  // exponent with which the sky follows the sun level
                                // (0: sky independent, 1: proportional)
    std::vector<Step> steps;    // in time order; level before the first is 1
  };

  // against_sun: the sun placed relative to the camera's look direction.
  struct AgainstSunOptions {
    double look_azimuth_deg = 90.0;   // azimuth the camera looks along, deg (90: east,
                                      // the handheld plan facing the tower from the west)
    double azimuth_offset_deg = 0.0;  // sun azimuth minus look azimuth, deg
    double elevation_deg = 10.0;      // sun elevation, deg (low: inside the view)
  };

  // flashes: seeded glint events, at most one per slot of 1 / rate_hz.
  struct FlashOptions {
    double rate_hz = 0.5;      // slots per second (mean flash rate x probability)
    double probability = 1.0;  // chance that a slot holds a flash, [0, 1]
    double duration_s = 0.2;   // length of one flash, s (<= 1 / rate_hz)
    double gain = 4.0;         // peak sun irradiance during a flash, x nominal (>= 1)
    double sweep_deg = 3.0;    // sweep of the sun direction across a flash, deg
    double start_s = 0.0;      // no flashes before this time, s
  };

  struct Options {
    LightingProfile profile = LightingProfile::kNormal;  // which time variation
    uint64_t seed = 1;  // the run's seed (set by the caller, not read from YAML)
    SunOptions sun;
    SkyOptions sky;
    CloudOptions clouds;
    LightChangeOptions light_change;       // used by profile light_change
    AgainstSunOptions against_sun;         // used by profile against_sun
    FlashOptions flashes;                  // used by profile flashes
    ExposureController::Options exposure;  // camera exposure (for ExposureController)
    std::string file;  // where the options were read from, for messages

    // True when every field is finite and in range.
    bool Check() const;
  };

  // `anchor` places the site for sun.use_clock. Throws slam::InputError
  // naming the first bad option when !options.Check().
  Lighting(const Options& options, const GeodeticAnchor& anchor);

  // Sun and sky at `t_s` seconds from the sequence start (any t, any order).
  SunSky At(double t_s) const;
  // The cloud shadows at `t_s` (the same values At() writes into SunSky).
  CloudState CloudsAt(double t_s) const;
  // Sun irradiance multiplier of the profile at `t_s` (1 = steady; light
  // change, steps and flashes move it), before extinction.
  double SunLevelAt(double t_s) const;
  // The sun's azimuth and elevation (deg) before profile effects at `t_s`.
  Eigen::Vector2d SunAzElAt(double t_s) const;

  // The options this lighting was built with.
  const Options& options() const { return options_; }
  // The site the clock-driven sun is computed for.
  const GeodeticAnchor& anchor() const { return anchor_; }

 private:
  // Flash pulse in [0, 1] at t_s and the sweep offset (daz, del) it causes, deg.
  double FlashPulse(double t_s, Eigen::Vector2d* sweep_deg) const;

  Options options_;
  GeodeticAnchor anchor_;
  double julian_day_start_ = 0.0;  // UT Julian day at t = 0 (clock mode)
  uint64_t seed_ = 0;              // lighting's own stream, derived from options.seed
};

// Where the sun is relative to a look direction (e.g. the camera's optical
// axis, world ENU).
struct SunInView {
  double angle_deg = 0.0;             // angle between the look direction and the sun, deg
  double azimuth_offset_deg = 0.0;    // sun azimuth minus look azimuth, (-180, 180] deg
  double elevation_offset_deg = 0.0;  // sun elevation minus look elevation, deg
};
// The sun of `sun_sky` seen from a look direction `look_world` (any length).
SunInView SunRelativeToLook(const SunSky& sun_sky, const Eigen::Vector3d& look_world);

// Sun azimuth of a SunSky, clockwise from north, [0, 360) deg.
double SunAzimuthDeg(const SunSky& sun_sky);

// Reads a lighting file; `overrides` are `--set lighting.X=V` options. Throws
// slam::InputError naming file, line and field for anything malformed. The
// caller sets Options::seed.
Lighting::Options LoadLightingOptions(
    const std::string& path, const std::vector<slam::YamlOverride>& overrides = {});
// Same from text (tests); `name` stands for the file name in messages.
Lighting::Options ParseLightingOptions(
    const std::string& text, const std::string& name,
    const std::vector<slam::YamlOverride>& overrides = {});
// Every field the reader reads, as it declares them, for the generated
// reference (slam/core/field_docs.h): read from built-in examples that give
// the sun by angles and by the clock.
slam::FieldLog DescribeLightingOptions();

}  // namespace ptisim::sim
