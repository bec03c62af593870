#include "sim/render/shading.h"

#include <algorithm>
#include <cmath>

#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

constexpr float kPi = 3.14159265358979f;

Rgb Bilinear(const Texture::Level& level, float u, float v) {
  // Texel centres at (i + 0.5) / width, wrapping in both directions.
  const float x = u * level.width - 0.5f, y = v * level.height - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  // u, v are in [0, 1), so the left/top texel is in [-1, size - 1]: wrap
  // by comparison, not division.
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const int x0 = ix < 0 ? level.width - 1 : std::min(ix, level.width - 1);
  const int y0 = iy < 0 ? level.height - 1 : std::min(iy, level.height - 1);
  const int x1 = x0 + 1 == level.width ? 0 : x0 + 1;
  const int y1 = y0 + 1 == level.height ? 0 : y0 + 1;
  const float* to_linear = SrgbToLinearTable();
  const auto texel = [&](int xi, int yi) {
    const uint8_t* p = &level.srgb[(static_cast<size_t>(yi) * level.width + xi) * 3];
    return Rgb(to_linear[p[0]], to_linear[p[1]], to_linear[p[2]]);
  };
  return (1 - ty) * ((1 - tx) * texel(x0, y0) + tx * texel(x1, y0)) +
         ty * ((1 - tx) * texel(x0, y1) + tx * texel(x1, y1));
}

}  // namespace

Rgb SampleTexture(const Texture& texture, const Eigen::Vector2f& uv, float lod) {
  if (texture.mips.empty()) return Rgb::Ones();
  const float max_level = static_cast<float>(texture.mips.size() - 1);
  lod = std::clamp(lod, 0.0f, max_level);
  const int l0 = static_cast<int>(lod);
  const int l1 = std::min(l0 + 1, static_cast<int>(max_level));
  // Blend two levels only away from a level: within 0.15 of one the other
  // contributes too little to see, and skipping it halves the lookups.
  float t = lod - l0;
  if (t < 0.15f) t = 0.0f;
  if (t > 0.85f) t = 1.0f;
  // Keep uv small before scaling: large repeats lose float precision.
  const float u = uv.x() - std::floor(uv.x()), v = uv.y() - std::floor(uv.y());
  if (t == 0.0f || l0 == l1) return Bilinear(texture.mips[l0], u, v);
  if (t == 1.0f) return Bilinear(texture.mips[l1], u, v);
  return (1 - t) * Bilinear(texture.mips[l0], u, v) +
         t * Bilinear(texture.mips[l1], u, v);
}

SurfaceSample EvaluateMaterial(const Material& m, const Texture* texture,
                               const Eigen::Vector2f& uv, float lod) {
  Rgb base = m.base_color;
  if (texture != nullptr) base = base.cwiseProduct(SampleTexture(*texture, uv, lod));
  SurfaceSample s;
  const float dielectric_f0 = 0.08f * m.specular;
  s.diffuse_albedo = base * (1.0f - m.metallic);
  s.f0 = Rgb::Constant(dielectric_f0 * (1.0f - m.metallic)) + base * m.metallic;
  s.alpha = std::max(m.roughness * m.roughness, 1e-3f);
  return s;
}

float GgxD(float n_dot_h, float alpha) {
  const float a2 = alpha * alpha;
  const float d = n_dot_h * n_dot_h * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * d * d);
}

float SmithVisibility(float n_dot_l, float n_dot_v, float alpha) {
  // Hammon's (GDC 2017) fit of the height-correlated Smith term: within a
  // few percent, without the two square roots.
  const float denom =
      2.0f * n_dot_l * n_dot_v * (1.0f - alpha) + (n_dot_l + n_dot_v) * alpha;
  return 0.5f / std::max(denom, 1e-7f);
}

Rgb SpecularTimesCos(const SurfaceSample& s, const Eigen::Vector3f& n,
                     const Eigen::Vector3f& v, const Eigen::Vector3f& l) {
  const float n_dot_l = n.dot(l);
  const float n_dot_v = std::max(n.dot(v), 1e-4f);
  if (n_dot_l <= 0.0f) return Rgb::Zero();
  const Eigen::Vector3f h = (v + l).normalized();
  const float n_dot_h = std::max(n.dot(h), 0.0f);
  const Rgb f = FresnelSchlick(s.f0, std::max(v.dot(h), 0.0f));
  return f *
         (GgxD(n_dot_h, s.alpha) * SmithVisibility(n_dot_l, n_dot_v, s.alpha) * n_dot_l);
}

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
  const float solid_angle = 2.0f * kPi * (1.0f - cos_sun_radius);
  sun_disc_radiance = sun_irradiance / std::max(solid_angle, 1e-9f);
}

Rgb SkyModel::Radiance(const Eigen::Vector3f& d, bool with_sun_disc) const {
  if (d.z() < 0.0f) {
    // Below the horizon: haze fading into the ground bounce.
    const float t = std::min(-d.z() * 4.0f, 1.0f);
    return (1 - t) * horizon + t * ground;
  }
  const float t = std::sqrt(d.z());
  Rgb sky = (1 - t) * horizon + t * zenith;
  const float cos_sun = d.dot(sun_dir);
  // Aureole: forward scattering around the sun, strongest near the disc; two
  // rational lobes in (1 - cos), about exp(-8 angle) and exp(-1.5 angle).
  const float x = 1.0f - cos_sun;
  sky += horizon * (aureole * (4.0f / (1.0f + 244.0f * x) + 0.5f / (1.0f + 7.7f * x)));
  if (with_sun_disc && cos_sun >= cos_sun_radius) sky += sun_disc_radiance;
  return sky;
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

Rgb SkyModel::AmbientOverPi(const Eigen::Vector3f& n) const {
  const float up = 0.5f + 0.5f * n.z();
  // The bright sky around the sun lights surfaces that face it: backlit
  // sides stay darker, as they do under a real sky.
  const float towards_sun = 0.5f + 0.5f * n.dot(sun_dir);
  const Rgb sky_mean =
      0.5f * (zenith + horizon) + horizon * (0.5f * aureole * towards_sun * towards_sun);
  return up * sky_mean + (1.0f - up) * ground;
}

}  // namespace ptisim::sim
