#include "sim/render/shading.h"

#include <algorithm>
#include <cmath>

#include "slam/core/random.h"

namespace ptisim::sim {

SkyModel::SkyModel(const SunSky& ss)
    : sun_dir(ss.sun_direction.normalized().cast<float>()),
      sun_irradiance(ss.sun_irradiance),
      zenith(ss.sky_zenith),
      horizon(ss.sky_horizon),
      ground(ss.ground_bounce),
      aureole(ss.aureole),
      cloud_coverage(std::clamp(ss.cloud_coverage, 0.0f, 1.0f)),
      cloud_scale_m(std::max(ss.cloud_scale_m, 1e-3f)),
      cloud_opacity(std::clamp(ss.cloud_opacity, 0.0f, 1.0f)),
      cloud_offset_m(ss.cloud_offset_m) {
  sun_radius_rad = static_cast<float>(0.5 * ss.sun_angular_diameter_deg * M_PI / 180.0);
  cos_sun_radius = std::cos(sun_radius_rad);
  const float solid_angle = 2.0f * kPiF * (1.0f - cos_sun_radius);
  sun_disc_radiance = sun_irradiance / std::max(solid_angle, 1e-9f);
}

namespace {

// Smooth value noise in [0, 1] on a unit lattice, hashed from the seed.
float ValueNoise(uint64_t seed, float x, float y) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int64_t ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  const auto lattice = [&](int64_t i, int64_t j) {
    return static_cast<float>(slam::HashToUnit(
        slam::Mix64(seed ^ (static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL))));
  };
  const float tx = x - fx, ty = y - fy;
  const float sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const float a = lattice(ix, iy), b = lattice(ix + 1, iy);
  const float c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
  return (1 - sy) * ((1 - sx) * a + sx * b) + sy * ((1 - sx) * c + sx * d);
}

}  // namespace

float SkyModel::CloudTransmittance(const Eigen::Vector3f& p) const {
  if (cloud_coverage <= 0.0f) return 1.0f;
  // The ground position stands in for the point where the sun ray crosses
  // the cloud deck: at inspection scales the offset is a constant shift.
  const float x = (p.x() - cloud_offset_m.x()) / cloud_scale_m;
  const float y = (p.y() - cloud_offset_m.y()) / cloud_scale_m;
  const float n = 0.55f * ValueNoise(cloud_seed, x, y) +
                  0.30f * ValueNoise(cloud_seed + 1, 2.1f * x, 2.1f * y) +
                  0.15f * ValueNoise(cloud_seed + 2, 4.3f * x, 4.3f * y);
  // Noise above the threshold is cloud; the threshold moves with coverage
  // (the octave sum spreads over about [0.2, 0.8]); a soft edge gives cloud
  // borders a penumbra.
  const float threshold = 0.8f - 0.6f * cloud_coverage;
  const float t = std::clamp((n - threshold) / 0.06f + 0.5f, 0.0f, 1.0f);
  return 1.0f - cloud_opacity * t;
}

}  // namespace ptisim::sim
