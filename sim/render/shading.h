#pragma once
// Surface and sky shading used by the renderer: GGX microfacet specular with
// Schlick's Fresnel and Smith masking, Lambertian diffuse, filtered texture
// lookups and the sky dome. Everything in linear RGB floats.

#include <Eigen/Core>

#include "sim/render/sun_sky.h"
#include "sim/scene/scene.h"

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

}  // namespace ptisim::sim
