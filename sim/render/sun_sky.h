#pragma once
// Lighting at one instant: a sun with angular size and a sky dome. Units are
// relative: a white diffuse surface facing a sun of irradiance pi has
// radiance 1. sim/lighting produces one of these per frame.

#include <Eigen/Core>

namespace ptisim::sim {

struct SunSky {
  Eigen::Vector3d sun_direction{0.5, -0.3,
                                0.81};  // world ENU, towards the sun (normalised on use)
  double sun_angular_diameter_deg = 0.53;  // the solar disc; sets shadow softness
  Eigen::Vector3f sun_irradiance{3.14f, 3.05f,
                                 2.90f};  // linear RGB, on a surface facing the sun
  Eigen::Vector3f sky_zenith{0.10f, 0.17f, 0.36f};     // sky radiance straight up
  Eigen::Vector3f sky_horizon{0.38f, 0.43f, 0.50f};    // sky radiance at the horizon
  Eigen::Vector3f ground_bounce{0.12f, 0.11f, 0.10f};  // radiance from below the horizon
  float aureole = 0.6f;  // brightness of the glow around the sun (x horizon radiance)
  // Lens veil when the sun is near the view (x sun irradiance).
  float veiling_glare = 0.02f;
  // Cloud shadows drifting over the ground: sunlight is multiplied by a
  // noise field over ENU x-y (seeded by the renderer's seed) that has moved
  // by +cloud_offset_m.
  float cloud_coverage = 0.0f;  // fraction of ground in cloud shadow, [0, 1]
  float cloud_scale_m = 40.0f;  // typical cloud size on the ground, metres
  Eigen::Vector2f cloud_offset_m{0.0f, 0.0f};  // drift of the field (wind x time), metres
  float cloud_opacity = 0.8f;                  // fraction of sunlight a cloud blocks

  // Elevation of the sun above the horizon, degrees.
  double SunElevationDeg() const;
};

// Sun direction (towards the sun) from azimuth (clockwise from north) and
// elevation above the horizon, degrees, in ENU.
Eigen::Vector3d SunDirectionFromAzEl(double azimuth_deg, double elevation_deg);

}  // namespace ptisim::sim
