#pragma once
// Surface and sky shading used by the renderer: GGX microfacet specular with
// Schlick's Fresnel and Smith masking, Lambertian diffuse, filtered texture
// lookups and the sky dome. Everything in linear RGB floats.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "sim/render/sun_sky.h"
#include "sim/scene/scene.h"
#include "slam/core/angles.h"

namespace ptisim::sim {

using Rgb = Eigen::Vector3f;

// Shading inputs of a material at one surface point.
struct SurfaceSample {
  Rgb diffuse_albedo = Rgb::Zero();  // Lambertian reflectance
  Rgb f0 = Rgb::Zero();              // specular reflectance at normal incidence
  float alpha = 1.0f;                // GGX roughness (perceptual roughness squared)
};

// Material and texture at a point; `lod` is the mip level (log2 of texels per
// pixel footprint).
SurfaceSample EvaluateMaterial(const Material& material, const Texture* texture,
                               const Eigen::Vector2f& uv, float lod);

// Trilinear mip-mapped lookup with wrap-around, linear RGB.
Rgb SampleTexture(const Texture& texture, const Eigen::Vector2f& uv, float lod);

// Schlick's Fresnel: f0 + (1 - f0)(1 - cos)^5.
inline Rgb FresnelSchlick(const Rgb& f0, float cos_theta) {
  const float m = 1.0f - cos_theta;
  const float m2 = m * m;
  return f0 + (Rgb::Ones() - f0) * (m2 * m2 * m);
}

// GGX normal distribution D(h) for cos(n, h) and alpha.
float GgxD(float n_dot_h, float alpha);
// Height-correlated Smith visibility V = G / (4 n.l n.v) (Hammon's fit).
float SmithVisibility(float n_dot_l, float n_dot_v, float alpha);

// Specular BRDF times cos(n, l): the radiance per unit irradiance reflected
// from direction l to v (all unit vectors, n facing v).
Rgb SpecularTimesCos(const SurfaceSample& s, const Eigen::Vector3f& n,
                     const Eigen::Vector3f& v, const Eigen::Vector3f& l);

// Precomputed lighting terms for one SunSky.
struct SkyModel {
  explicit SkyModel(const SunSky& sun_sky);
  // Sky radiance seen along unit direction d; `with_sun_disc` adds the solar
  // disc (primary rays) — reflections leave it to the analytic highlight.
  Rgb Radiance(const Eigen::Vector3f& d, bool with_sun_disc) const;
  // Diffuse sky + ground-bounce radiance reaching a Lambertian surface with
  // normal n, divided by pi (so multiplying by albedo gives radiance).
  Rgb AmbientOverPi(const Eigen::Vector3f& n) const;

  Eigen::Vector3f sun_dir;  // unit, towards the sun
  Rgb sun_irradiance;
  float cos_sun_radius;  // cos of the solar disc's angular radius
  float sun_radius_rad;
  Rgb sun_disc_radiance;  // irradiance / solid angle of the disc
  Rgb zenith, horizon, ground;
  float aureole;
  // Cloud shadow field (see SunSky); the renderer sets the seed.
  float cloud_coverage, cloud_scale_m, cloud_opacity;
  Eigen::Vector2f cloud_offset_m;
  uint64_t cloud_seed = 0;
  // Fraction of sunlight reaching world point p through the clouds, [0, 1].
  float CloudTransmittance(const Eigen::Vector3f& p) const;
};

// Inline definitions: the renderer calls these per ray. Inlined into its Light
// and Resolve (renderer.cc flattens both), rendering takes about 5 % less CPU
// than with out-of-line calls, for the same images.

namespace internal {

// One mip level, bilinear, wrapping.
inline Rgb Bilinear(const Texture::Level& level, float u, float v) {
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

}  // namespace internal

inline Rgb SampleTexture(const Texture& texture, const Eigen::Vector2f& uv, float lod) {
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
  if (t == 0.0f || l0 == l1) return internal::Bilinear(texture.mips[l0], u, v);
  if (t == 1.0f) return internal::Bilinear(texture.mips[l1], u, v);
  return (1 - t) * internal::Bilinear(texture.mips[l0], u, v) +
         t * internal::Bilinear(texture.mips[l1], u, v);
}

inline SurfaceSample EvaluateMaterial(const Material& m, const Texture* texture,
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

inline float GgxD(float n_dot_h, float alpha) {
  const float a2 = alpha * alpha;
  const float d = n_dot_h * n_dot_h * (a2 - 1.0f) + 1.0f;
  return a2 / (kPiF * d * d);
}

inline float SmithVisibility(float n_dot_l, float n_dot_v, float alpha) {
  // Hammon's (GDC 2017) fit of the height-correlated Smith term: within a
  // few percent, without the two square roots.
  const float denom =
      2.0f * n_dot_l * n_dot_v * (1.0f - alpha) + (n_dot_l + n_dot_v) * alpha;
  return 0.5f / std::max(denom, 1e-7f);
}

inline Rgb SpecularTimesCos(const SurfaceSample& s, const Eigen::Vector3f& n,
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

inline Rgb SkyModel::Radiance(const Eigen::Vector3f& d, bool with_sun_disc) const {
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

inline Rgb SkyModel::AmbientOverPi(const Eigen::Vector3f& n) const {
  const float up = 0.5f + 0.5f * n.z();
  // The bright sky around the sun lights surfaces that face it: backlit
  // sides stay darker, as they do under a real sky.
  const float towards_sun = 0.5f + 0.5f * n.dot(sun_dir);
  const Rgb sky_mean =
      0.5f * (zenith + horizon) + horizon * (0.5f * aureole * towards_sun * towards_sun);
  return up * sky_mean + (1.0f - up) * ground;
}

}  // namespace ptisim::sim
