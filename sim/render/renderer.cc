#include "sim/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "sim/render/embree_scene.h"
#include "sim/render/ray_packets.h"
#include "sim/render/scratch_pool.h"
#include "sim/render/shading.h"
#include "sim/scene/mesh_builder.h"
#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr unsigned kNoHit = RTC_INVALID_GEOMETRY_ID;

using Eigen::Vector3f;

// What a camera ray found, before lighting.
struct SurfaceHit {
  bool valid = false;
  Vector3f position, normal, geometric_normal, view;  // unit vectors face the viewer
  SurfaceSample surface;
  unsigned geom = kNoHit;
  float distance = kInf;
};

// Per-frame constants shared by all tiles.
struct FrameContext {
  const RenderRequest* request;
  SkyModel sky;
  std::vector<Eigen::Matrix3f> world_from_cam_rotation;  // per sample
  std::vector<Vector3f> camera_centre;                   // per sample
  std::vector<Eigen::Vector2f> pixel_offset;             // per sample, pixels
  std::shared_ptr<const std::vector<Vector3f>>
      ray_grid;                       // normalised-plane (x, y, 1) per pixel centre
  float pixel_angle;                  // radians per pixel at the centre
  std::vector<Vector3f> sun_samples;  // unit directions spread over the solar disc
  Vector3f veil;                      // uniform lens veil radiance
};

// log2 to within 0.01 (plenty for a mip level): the float's exponent plus a
// quadratic in its mantissa through log2 at 0.5, 0.75 and 1.
inline float FastLog2(float x) {
  // x = m 2^e with m in [0.5, 1), read from the bits (x > 0 and normal).
  uint32_t bits = 0;
  std::memcpy(&bits, &x, sizeof(bits));
  const int exponent = static_cast<int>((bits >> 23) & 0xFF) - 126;
  bits = (bits & 0x807FFFFFu) | (126u << 23);
  float m = 0.0f;
  std::memcpy(&m, &bits, sizeof(m));
  return static_cast<float>(exponent) - 2.67968f + m * (4.03904f - 1.35936f * m);
}

// Fixed, evenly spread points in the unit disc (a sunflower spiral), for
// soft-shadow directions without per-ray trigonometry.
constexpr int kDiscSamples = 64;
const std::vector<Eigen::Vector2f>& DiscSamples() {
  static const std::vector<Eigen::Vector2f> samples = [] {
    std::vector<Eigen::Vector2f> s;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kDiscSamples; ++i) {
      const double r = std::sqrt((i + 0.5) / kDiscSamples), phi = i * golden;
      s.emplace_back(static_cast<float>(r * std::cos(phi)),
                     static_cast<float>(r * std::sin(phi)));
    }
    return s;
  }();
  return samples;
}

void InitRay(RTCRayHit* rh, const Vector3f& org, const Vector3f& dir, float tnear,
             float tfar) {
  RTCRay& r = rh->ray;
  r.org_x = org.x();
  r.org_y = org.y();
  r.org_z = org.z();
  r.dir_x = dir.x();
  r.dir_y = dir.y();
  r.dir_z = dir.z();
  r.tnear = tnear;
  r.tfar = tfar;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  rh->hit.geomID = kNoHit;
  rh->hit.primID = kNoHit;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Runs body(y) for every row, on TBB's threads unless num_threads == 1.
template <typename Body>
void ParallelRows(int rows, int num_threads, const Body& body) {
  if (num_threads == 1) {
    for (int y = 0; y < rows; ++y) body(y);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, rows, 16),
                    [&](const tbb::blocked_range<int>& r) {
                      for (int y = r.begin(); y < r.end(); ++y) body(y);
                    });
}

// Buffers one thread reuses for every tile it traces.
struct TileScratch {
  std::vector<RTCRayHit> primary, mirror;
  std::vector<RTCRay> shadow, mirror_shadow;
  std::vector<SurfaceHit> hits, mirror_hits;
  std::vector<int> shadow_owner, mirror_owner, mirror_shadow_owner;
  std::vector<Rgb> accum, spec_accum, reflected;
  std::vector<float> visibility, mirror_vis;
  std::vector<uint8_t> traced;
  std::vector<int> pixel_x, pixel_y;  // pixel of each ray slot
  void Reset(int n) {
    primary.resize(n);
    hits.resize(n);
    accum.assign(n, Rgb::Zero());
    spec_accum.assign(n, Rgb::Zero());
  }
};

}  // namespace

struct Renderer::Impl {
  explicit Impl(const Scene& scene) : bvh(scene) {}
  EmbreeScene bvh;
  // Camera-frame ray of every pixel centre for the last camera seen.
  std::shared_ptr<const std::vector<Vector3f>> RayGrid(const slam::Camera& camera);
  std::mutex ray_grid_mutex;
  std::optional<slam::Camera> ray_grid_camera;
  std::shared_ptr<const std::vector<Vector3f>> ray_grid;
  // Per-pixel specular radiance of a frame, for its glint mask.
  ScratchPool<cv::Mat> specular_buffers;

  // Resolve and Light are flattened: the shading functions they call are
  // inlined (shading.h), which took about 5 % off the render time.
  SurfaceHit Resolve(const Scene& scene, const RTCRayHit& rh, float pixel_angle,
                     float lod_bias) const;
  Rgb Light(const SkyModel& sky, const SurfaceHit& hit, float sun_visibility,
            const Rgb& reflection, bool traced_reflection, Rgb* specular_out) const;
  void RenderTile(const Scene& scene, const Options& options, const FrameContext& frame,
                  int x0, int y0, int x1, int y1, RenderedFrame* out,
                  cv::Mat* specular) const;
  // The frame's tiles, in parallel unless options.num_threads is 1.
  void RenderTiles(const Scene& scene, const Options& options, const FrameContext& frame,
                   RenderedFrame* out, cv::Mat* specular) const;
  // RenderTile's steps for sample `s`: camera rays through the tile's pixels
  // (packets of 16); their hits resolved, with shadow rays towards the sun
  // (visibility) and mirror rays queued; the mirror rays traced and shaded
  // (reflected, traced); and, from sample 0, the ground-truth layers.
  void TracePrimaries(const Options& options, const FrameContext& frame, int s,
                      TileScratch* t) const;
  void ResolvePrimaries(const Scene& scene, const Options& options,
                        const FrameContext& frame, int s, TileScratch* t) const;
  void TraceMirrors(const Scene& scene, const Options& options, const FrameContext& frame,
                    TileScratch* t) const;
  void WriteTruth(const Scene& scene, const FrameContext& frame, const TileScratch& t,
                  RenderedFrame* out) const;
  void Occluded(std::vector<RTCRay>* rays) const {
    OccludedPackets16(bvh.handle(), rays);
  }
  void Intersect(std::vector<RTCRayHit>* rays, bool coherent) const {
    if (rays->empty()) return;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                             : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    rtcIntersect1M(bvh.handle(), &context, rays->data(),
                   static_cast<unsigned>(rays->size()), sizeof(RTCRayHit));
  }
};

bool Renderer::Options::Check() const {
  return samples_per_pixel >= 1 && samples_per_pixel <= 256 && specular_bounces >= 0 &&
         specular_bounces <= 1 && mirror_roughness >= 0.0f && mirror_roughness <= 1.0f &&
         std::isfinite(texture_lod_bias) && glint_threshold > 0.0f && tile_size >= 4 &&
         tile_size <= 256 && num_threads >= 0;
}

Renderer::Renderer(const Scene& scene, const Options& options)
    : scene_(scene), options_(options), sensor_(options.sensor) {
  if (!options.Check()) throw slam::InputError("renderer options out of range");
  for (const Mesh& m : scene.meshes) {
    PTISIM_CHECK(m.material >= 0 && m.material < static_cast<int>(scene.materials.size()))
        << "mesh " << m.name << " has no material";
  }
  impl_ = std::make_unique<Impl>(scene);
}

Renderer::~Renderer() = default;

[[gnu::flatten]] SurfaceHit Renderer::Impl::Resolve(const Scene& scene,
                                                    const RTCRayHit& rh,
                                                    float pixel_angle,
                                                    float lod_bias) const {
  SurfaceHit hit;
  if (rh.hit.geomID == kNoHit) return hit;
  hit.valid = true;
  hit.geom = rh.hit.geomID;
  hit.distance = rh.ray.tfar;
  const Mesh& mesh = scene.meshes[rh.hit.geomID];
  const Eigen::Vector3i& tri = mesh.triangles[rh.hit.primID];
  const float u = rh.hit.u, v = rh.hit.v, w = 1.0f - u - v;
  const Vector3f dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  hit.view = -dir;  // every ray direction is unit
  hit.position = Vector3f(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z) + rh.ray.tfar * dir;
  if (bvh.IsFlat(rh.hit.geomID, rh.hit.primID)) {
    // Planar face: the stored unit vertex normal is the face normal.
    hit.normal = hit.geometric_normal = mesh.normals[tri[0]];
  } else {
    hit.geometric_normal = Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
    hit.normal = mesh.normals.empty()
                     ? hit.geometric_normal
                     : (w * mesh.normals[tri[0]] + u * mesh.normals[tri[1]] +
                        v * mesh.normals[tri[2]])
                           .normalized();
  }
  // Two-sided surfaces: both normals face the viewer.
  if (hit.geometric_normal.dot(hit.view) < 0)
    hit.geometric_normal = -hit.geometric_normal;
  if (hit.normal.dot(hit.geometric_normal) < 0) hit.normal = -hit.normal;
  const Material& material = scene.materials[mesh.material];
  const Texture* texture = material.base_color_texture >= 0 && !mesh.uvs.empty()
                               ? &scene.textures[material.base_color_texture]
                               : nullptr;
  Eigen::Vector2f uv = Eigen::Vector2f::Zero();
  float lod = 0.0f;
  if (texture != nullptr) {
    uv = w * mesh.uvs[tri[0]] + u * mesh.uvs[tri[1]] + v * mesh.uvs[tri[2]];
    // Pixel footprint on the surface: the geometric mean of its two axes
    // (distance * pixel angle, stretched by 1/cos at grazing angles).
    const float cos_view = std::max(hit.geometric_normal.dot(hit.view), 0.05f);
    const float footprint_m = hit.distance * pixel_angle / std::sqrt(cos_view);
    const float texels =
        footprint_m * bvh.UvPerMetre(hit.geom, rh.hit.primID) * texture->width;
    lod = FastLog2(std::max(texels, 1e-6f)) + lod_bias;
  }
  hit.surface = EvaluateMaterial(material, texture, uv, lod);
  if (hit.surface.alpha < 0.1f && !mesh.normals.empty()) {
    // Specular anti-aliasing: a smooth curved surface turns its normal across
    // one pixel; widening the lobe by that spread keeps a sub-pixel sun glint
    // from vanishing between pixel centres (its energy spreads over the pixel).
    float curvature = 0.0f;  // normal change per metre over the triangle's edges
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      const float len = (mesh.positions[a] - mesh.positions[b]).norm();
      if (len > 1e-7f)
        curvature = std::max(curvature, (mesh.normals[a] - mesh.normals[b]).norm() / len);
    }
    const float spread = curvature * hit.distance * pixel_angle;
    hit.surface.alpha = std::min(
        std::sqrt(hit.surface.alpha * hit.surface.alpha + 0.5f * spread * spread), 0.3f);
  }
  return hit;
}

[[gnu::flatten]] Rgb Renderer::Impl::Light(const SkyModel& sky, const SurfaceHit& hit,
                                           float sun_visibility, const Rgb& reflection,
                                           bool traced_reflection,
                                           Rgb* specular_out) const {
  const SurfaceSample& s = hit.surface;
  const float n_dot_v = std::max(hit.normal.dot(hit.view), 1e-4f);
  const Rgb fresnel_view = FresnelSchlick(s.f0, n_dot_v);
  const Rgb diffuse_weight = s.diffuse_albedo.cwiseProduct(Rgb::Ones() - fresnel_view);
  Rgb diffuse = diffuse_weight.cwiseProduct(sky.AmbientOverPi(hit.normal));
  Rgb specular = Rgb::Zero();
  const float n_dot_l = hit.normal.dot(sky.sun_dir);
  if (sun_visibility > 0.0f && n_dot_l > 0.0f) {
    diffuse += diffuse_weight.cwiseProduct(sky.sun_irradiance) *
               (n_dot_l / kPiF * sun_visibility);
    // The solar disc widens the highlight of very smooth surfaces.
    SurfaceSample widened = s;
    widened.alpha =
        std::sqrt(s.alpha * s.alpha + sky.sun_radius_rad * sky.sun_radius_rad);
    specular += SpecularTimesCos(widened, hit.normal, hit.view, sky.sun_dir)
                    .cwiseProduct(sky.sun_irradiance) *
                sun_visibility;
  }
  // Environment reflection: the traced mirror ray, or the sky blurred by
  // roughness for rough surfaces.
  Rgb environment = reflection;
  if (!traced_reflection) {
    const Vector3f r = (2.0f * n_dot_v * hit.normal - hit.view).normalized();
    const float rough = std::min(std::sqrt(s.alpha), 1.0f);
    environment =
        (1.0f - rough) * sky.Radiance(r, false) + rough * sky.AmbientOverPi(hit.normal);
  }
  specular += fresnel_view.cwiseProduct(environment);
  if (specular_out != nullptr) *specular_out = specular;
  return diffuse + specular;
}

namespace {

// The tile's pixels in 4x4 blocks, so each packet of 16 camera rays is coherent.
void BlockOrder(int x0, int y0, int x1, int y1, std::vector<int>* px,
                std::vector<int>* py) {
  px->clear();
  py->clear();
  for (int by = y0; by < y1; by += 4) {
    for (int bx = x0; bx < x1; bx += 4) {
      for (int y = by; y < std::min(by + 4, y1); ++y) {
        for (int x = bx; x < std::min(bx + 4, x1); ++x) {
          px->push_back(x);
          py->push_back(y);
        }
      }
    }
  }
}

// A jittered direction towards the solar disc (soft shadows). The jitter is
// anchored to the surface point, on a grid as fine as the pixel footprint,
// so penumbrae dither the same way frame after frame instead of flickering
// (which would breed unstable features for SLAM).
const Vector3f& SunSample(const FrameContext& frame, uint64_t seed, const SurfaceHit& h,
                          int sample) {
  const float footprint = std::max(h.distance * frame.pixel_angle, 1e-4f);
  const int level = std::ilogb(footprint);  // floor(log2): cells of 2^level metres
  const float inv_cell = std::ldexp(1.0f, -level);
  const auto cell = [&](int k) {
    return static_cast<uint64_t>(
        static_cast<int64_t>(std::floor(h.position[k] * inv_cell)));
  };
  const uint64_t key =
      slam::Mix64(seed ^ (cell(0) * 0x9E3779B97F4A7C15ULL) ^
                  (cell(1) * 0xC2B2AE3D27D4EB4FULL) ^ (cell(2) * 0x165667B19E3779F9ULL) ^
                  (static_cast<uint64_t>(level + 128) << 8) ^ sample);
  return frame.sun_samples[key & (kDiscSamples - 1)];
}

}  // namespace

void Renderer::Impl::TracePrimaries(const Options& options, const FrameContext& frame,
                                    int s, TileScratch* t) const {
  const RenderRequest& req = *frame.request;
  const int spp = options.samples_per_pixel;
  const Eigen::Matrix3f& rot = frame.world_from_cam_rotation[s];
  const Vector3f& centre = frame.camera_centre[s];
  const int n = static_cast<int>(t->pixel_x.size());
  for (int i = 0; i < n; ++i) {
    const int x = t->pixel_x[i], y = t->pixel_y[i];
    Vector3f d_cam;
    if (spp == 1) {
      d_cam = (*frame.ray_grid)[static_cast<size_t>(y) * req.camera.width + x];
    } else {
      const double jx = slam::HashUniform(options.seed, req.frame_index,
                                          y * req.camera.width + x, 2 * s);
      const double jy = slam::HashUniform(options.seed, req.frame_index,
                                          y * req.camera.width + x, 2 * s + 1);
      const Eigen::Vector2d pixel(x + frame.pixel_offset[s].x() + (jx - 0.5) / spp,
                                  y + frame.pixel_offset[s].y() + (jy - 0.5) / spp);
      d_cam = req.camera.CamFromImg(pixel).cast<float>();
    }
    // Grid rays are unit already; jittered ones are normalised here.
    InitRay(&t->primary[i], centre,
            spp == 1 ? Vector3f(rot * d_cam) : Vector3f((rot * d_cam).normalized()), 0.0f,
            kInf);
  }
  IntersectPackets16(bvh.handle(), &t->primary);
}

void Renderer::Impl::ResolvePrimaries(const Scene& scene, const Options& options,
                                      const FrameContext& frame, int s,
                                      TileScratch* t) const {
  const int n = static_cast<int>(t->pixel_x.size());
  t->shadow.clear();
  t->shadow_owner.clear();
  t->mirror.clear();
  t->mirror_owner.clear();
  for (int i = 0; i < n; ++i) {
    t->hits[i] =
        Resolve(scene, t->primary[i], frame.pixel_angle, options.texture_lod_bias);
    const SurfaceHit& h = t->hits[i];
    if (!h.valid) continue;
    const float eps = 1e-4f * std::max(1.0f, h.distance);
    const Vector3f origin = h.position + eps * h.geometric_normal;
    if (options.shadows && h.normal.dot(frame.sky.sun_dir) > 0.0f) {
      RTCRayHit tmp;
      InitRay(&tmp, origin, SunSample(frame, options.seed, h, s), 0.0f, kInf);
      t->shadow.push_back(tmp.ray);
      t->shadow_owner.push_back(i);
    }
    if (options.specular_bounces > 0 &&
        h.surface.alpha < options.mirror_roughness * options.mirror_roughness) {
      const Vector3f r = (2.0f * h.normal.dot(h.view) * h.normal - h.view).normalized();
      RTCRayHit tmp;
      InitRay(&tmp, origin, r, 0.0f, kInf);
      t->mirror.push_back(tmp);
      t->mirror_owner.push_back(i);
    }
  }
  Occluded(&t->shadow);
  t->visibility.assign(n, options.shadows ? 0.0f : 1.0f);
  for (size_t k = 0; k < t->shadow.size(); ++k) {
    // -inf marks occluded; clouds dim what the geometry lets through.
    const int owner = t->shadow_owner[k];
    t->visibility[owner] = t->shadow[k].tfar < 0.0f
                               ? 0.0f
                               : frame.sky.CloudTransmittance(t->hits[owner].position);
  }
}

void Renderer::Impl::TraceMirrors(const Scene& scene, const Options& options,
                                  const FrameContext& frame, TileScratch* t) const {
  const int n = static_cast<int>(t->pixel_x.size());
  t->reflected.assign(n, Rgb::Zero());
  t->traced.assign(n, 0);
  if (t->mirror.empty()) return;
  Intersect(&t->mirror, false);
  t->mirror_hits.resize(t->mirror.size());
  t->mirror_shadow.clear();
  t->mirror_shadow_owner.clear();
  for (size_t k = 0; k < t->mirror.size(); ++k) {
    const SurfaceHit& owner = t->hits[t->mirror_owner[k]];
    // Footprint grows with total path length; approximate with the sum.
    t->mirror_hits[k] =
        Resolve(scene, t->mirror[k],
                frame.pixel_angle *
                    (1.0f + owner.distance / std::max(t->mirror[k].ray.tfar, 1e-3f)),
                options.texture_lod_bias);
    const SurfaceHit& h = t->mirror_hits[k];
    if (h.valid && options.shadows && h.normal.dot(frame.sky.sun_dir) > 0.0f) {
      RTCRayHit tmp;
      InitRay(&tmp, h.position + 1e-4f * std::max(1.0f, h.distance) * h.geometric_normal,
              frame.sky.sun_dir, 0.0f, kInf);
      t->mirror_shadow.push_back(tmp.ray);
      t->mirror_shadow_owner.push_back(static_cast<int>(k));
    }
  }
  Occluded(&t->mirror_shadow);
  t->mirror_vis.assign(t->mirror.size(), options.shadows ? 0.0f : 1.0f);
  for (size_t k = 0; k < t->mirror_shadow.size(); ++k) {
    const int owner = t->mirror_shadow_owner[k];
    t->mirror_vis[owner] =
        t->mirror_shadow[k].tfar < 0.0f
            ? 0.0f
            : frame.sky.CloudTransmittance(t->mirror_hits[owner].position);
  }
  for (size_t k = 0; k < t->mirror.size(); ++k) {
    const int owner = t->mirror_owner[k];
    const SurfaceHit& h = t->mirror_hits[k];
    const Vector3f dir(t->mirror[k].ray.dir_x, t->mirror[k].ray.dir_y,
                       t->mirror[k].ray.dir_z);
    t->reflected[owner] =
        h.valid ? Light(frame.sky, h, t->mirror_vis[k], Rgb::Zero(), false, nullptr)
                : frame.sky.Radiance(dir.normalized(), false);
    t->traced[owner] = 1;
  }
}

void Renderer::Impl::WriteTruth(const Scene& scene, const FrameContext& frame,
                                const TileScratch& t, RenderedFrame* out) const {
  const Vector3f optical_axis = frame.world_from_cam_rotation[0].col(2);
  for (size_t i = 0; i < t.pixel_x.size(); ++i) {
    const int x = t.pixel_x[i], y = t.pixel_y[i];
    const SurfaceHit& h = t.hits[i];
    if (!h.valid) {
      out->depth.at<float>(y, x) = kInf;
      out->instance.at<uint16_t>(y, x) = 0;
      out->object_class.at<uint8_t>(y, x) = 0;
      out->normal.at<cv::Vec3f>(y, x) = cv::Vec3f(0, 0, 0);
      continue;
    }
    const Mesh& mesh = scene.meshes[h.geom];
    const Vector3f dir(t.primary[i].ray.dir_x, t.primary[i].ray.dir_y,
                       t.primary[i].ray.dir_z);
    out->depth.at<float>(y, x) = h.distance * dir.dot(optical_axis);
    out->instance.at<uint16_t>(y, x) =
        static_cast<uint16_t>(std::min<uint32_t>(mesh.instance_id, 65535));
    out->object_class.at<uint8_t>(y, x) = static_cast<uint8_t>(mesh.object_class);
    out->normal.at<cv::Vec3f>(y, x) = cv::Vec3f(h.normal.x(), h.normal.y(), h.normal.z());
  }
}

void Renderer::Impl::RenderTile(const Scene& scene, const Options& options,
                                const FrameContext& frame, int x0, int y0, int x1, int y1,
                                RenderedFrame* out, cv::Mat* specular_image) const {
  const int n = (x1 - x0) * (y1 - y0);
  const int spp = options.samples_per_pixel;
  // Per-thread scratch (scratch_pool.h), reused across tiles and frames (no allocation in
  // the steady state).
  thread_local TileScratch scratch;
  scratch.Reset(n);
  BlockOrder(x0, y0, x1, y1, &scratch.pixel_x, &scratch.pixel_y);
  for (int s = 0; s < spp; ++s) {
    TracePrimaries(options, frame, s, &scratch);
    // Resolve hits; shadow rays give the sun's visibility; one specular
    // bounce shades what the mirror rays see (with its own shadow rays) as
    // the reflected radiance.
    ResolvePrimaries(scene, options, frame, s, &scratch);
    TraceMirrors(scene, options, frame, &scratch);
    for (int i = 0; i < n; ++i) {
      const SurfaceHit& h = scratch.hits[i];
      if (!h.valid) {
        const RTCRay& ray = scratch.primary[i].ray;
        scratch.accum[i] +=
            frame.sky.Radiance(Vector3f(ray.dir_x, ray.dir_y, ray.dir_z), true);
        continue;
      }
      Rgb spec;
      scratch.accum[i] += Light(frame.sky, h, scratch.visibility[i], scratch.reflected[i],
                                scratch.traced[i] != 0, &spec);
      scratch.spec_accum[i] += spec;
    }
    // Ground truth from the first (centre, mid-exposure) sample.
    if (s == 0) WriteTruth(scene, frame, scratch, out);
  }
  const float inv = 1.0f / spp;
  for (int i = 0; i < n; ++i) {
    const int x = scratch.pixel_x[i], y = scratch.pixel_y[i];
    const Rgb c = scratch.accum[i] * inv + frame.veil;
    out->radiance.at<cv::Vec3f>(y, x) = cv::Vec3f(c.x(), c.y(), c.z());
    const Rgb sp = scratch.spec_accum[i] * inv;
    specular_image->at<float>(y, x) = (sp.x() + sp.y() + sp.z()) / 3.0f;
  }
}

RenderedFrame Renderer::Render(const RenderRequest& request) const {
  RenderedFrame frame;
  Render(request, &frame);
  return frame;
}

std::shared_ptr<const std::vector<Vector3f>> Renderer::Impl::RayGrid(
    const slam::Camera& cam) {
  std::lock_guard<std::mutex> lock(ray_grid_mutex);
  const auto same = [&](const slam::Camera& c) {
    return c.width == cam.width && c.height == cam.height && c.fx == cam.fx &&
           c.fy == cam.fy && c.cx == cam.cx && c.cy == cam.cy && c.k1 == cam.k1 &&
           c.k2 == cam.k2 && c.p1 == cam.p1 && c.p2 == cam.p2 && c.k3 == cam.k3;
  };
  if (!ray_grid_camera || !same(*ray_grid_camera)) {
    // Built once per camera: undistortion is iterative and costs per pixel.
    std::vector<Vector3f> grid(static_cast<size_t>(cam.width) * cam.height);
    for (int y = 0; y < cam.height; ++y) {
      for (int x = 0; x < cam.width; ++x) {
        grid[static_cast<size_t>(y) * cam.width + x] =
            cam.CamFromImg(Eigen::Vector2d(x, y)).normalized().cast<float>();
      }
    }
    ray_grid = std::make_shared<const std::vector<Vector3f>>(std::move(grid));
    ray_grid_camera = cam;
  }
  return ray_grid;
}

namespace {

// What every tile of a frame shares: sky, sun disc samples, the camera pose
// of each sample over the exposure with its pixel offset, the veiling glare.
// The ray grid is left to the caller.
FrameContext PrepareFrame(const RenderRequest& req, const Renderer::Options& options) {
  const slam::Camera& cam = req.camera;
  const int spp = options.samples_per_pixel;
  FrameContext frame{&req, SkyModel(req.sun_sky), {}, {}, {}, nullptr, 0.0f,
                     {},   Vector3f::Zero()};
  frame.sky.cloud_seed = slam::Mix64(options.seed ^ 0xC10D5ULL);
  frame.pixel_angle = static_cast<float>(1.0 / std::max(cam.fx, cam.fy));
  {
    const Vector3f t1 = AnyPerpendicular(frame.sky.sun_dir);
    const Vector3f t2 = frame.sky.sun_dir.cross(t1);
    for (const Eigen::Vector2f& d : DiscSamples()) {
      frame.sun_samples.push_back(
          (frame.sky.sun_dir + frame.sky.sun_radius_rad * (d.x() * t1 + d.y() * t2))
              .normalized());
    }
  }

  // Sample times spread over the exposure; stratified pixel offsets (AA).
  for (int s = 0; s < spp; ++s) {
    slam::Rigid3d pose = req.world_from_cam;
    if (req.world_from_cam_shutter_close && spp > 1) {
      const slam::Rigid3d open =
          slam::Interpolate(*req.world_from_cam_shutter_close, req.world_from_cam, 2.0);
      pose = slam::Interpolate(open, *req.world_from_cam_shutter_close, (s + 0.5) / spp);
    }
    frame.world_from_cam_rotation.push_back(pose.RotationMatrix().cast<float>());
    frame.camera_centre.push_back(pose.translation.cast<float>());
    const int side = static_cast<int>(std::ceil(std::sqrt(spp)));
    frame.pixel_offset.emplace_back(spp == 1 ? 0.0f : ((s % side) + 0.5f) / side - 0.5f,
                                    spp == 1 ? 0.0f : ((s / side) + 0.5f) / side - 0.5f);
  }
  // Veiling glare: light scattered inside the lens when the sun is near the view.
  const Vector3f axis = frame.world_from_cam_rotation[0].col(2);
  const float cos_angle = axis.dot(frame.sky.sun_dir);
  const float half_fov = std::atan(0.5f * cam.width / static_cast<float>(cam.fx));
  const float start = std::cos(std::min(half_fov + 0.45f, 3.0f));
  const float t = std::clamp((cos_angle - start) / (1.0f - start), 0.0f, 1.0f);
  frame.veil = frame.sky.sun_irradiance * (req.sun_sky.veiling_glare * t * t);
  return frame;
}

// Glints: a specular highlight brighter than `threshold` that dominates the
// pixel's radiance.
void MarkGlints(const cv::Mat& specular, const cv::Mat& radiance, float threshold,
                int num_threads, cv::Mat* glint) {
  ParallelRows(radiance.rows, num_threads, [&](int y) {
    const float* sp = specular.ptr<float>(y);
    const cv::Vec3f* rad = radiance.ptr<cv::Vec3f>(y);
    uint8_t* g = glint->ptr<uint8_t>(y);
    for (int x = 0; x < radiance.cols; ++x) {
      const float total = (rad[x][0] + rad[x][1] + rad[x][2]) * (1.0f / 3.0f);
      g[x] = (sp[x] > threshold && sp[x] > 0.5f * total) ? 255 : 0;
    }
  });
}

}  // namespace

void Renderer::Impl::RenderTiles(const Scene& scene, const Options& options,
                                 const FrameContext& frame, RenderedFrame* out,
                                 cv::Mat* specular) const {
  const slam::Camera& cam = frame.request->camera;
  const int ts = options.tile_size;
  const int tiles_x = (cam.width + ts - 1) / ts, tiles_y = (cam.height + ts - 1) / ts;
  const auto run_tile = [&](int tx, int ty) {
    RenderTile(scene, options, frame, tx * ts, ty * ts,
               std::min(cam.width, (tx + 1) * ts), std::min(cam.height, (ty + 1) * ts),
               out, specular);
  };
  if (options.num_threads == 1) {
    for (int ty = 0; ty < tiles_y; ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) run_tile(tx, ty);
    }
    return;
  }
  const auto body = [&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1),
                      [&](const tbb::blocked_range2d<int>& r) {
                        for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty) {
                          for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx)
                            run_tile(tx, ty);
                        }
                      });
  };
  if (options.num_threads > 0) {
    tbb::task_arena arena(options.num_threads);
    arena.execute(body);
  } else {
    body();
  }
}

void Renderer::Render(const RenderRequest& req, RenderedFrame* out_frame) const {
  RenderedFrame& out = *out_frame;
  const slam::Camera& cam = req.camera;
  PTISIM_CHECK(cam.Check()) << "invalid camera";
  FrameContext frame = PrepareFrame(req, options_);
  if (options_.samples_per_pixel == 1) frame.ray_grid = impl_->RayGrid(cam);

  out.t_ns = req.t_ns;
  out.world_from_cam = req.world_from_cam;
  // create() reuses a buffer of the right size; every pixel is written below.
  out.radiance.create(cam.height, cam.width, CV_32FC3);
  out.depth.create(cam.height, cam.width, CV_32FC1);
  out.instance.create(cam.height, cam.width, CV_16UC1);
  out.object_class.create(cam.height, cam.width, CV_8UC1);
  out.normal.create(cam.height, cam.width, CV_32FC3);
  out.glint.create(cam.height, cam.width, CV_8UC1);
  // Per-pixel specular radiance for the glint mask, held for the whole call
  // (scratch_pool.h); every pixel is written by the tiles.
  const ScratchPool<cv::Mat>::Lease specular_buffer = impl_->specular_buffers.Acquire();
  cv::Mat& specular = *specular_buffer;
  specular.create(cam.height, cam.width, CV_32FC1);
  impl_->RenderTiles(scene_, options_, frame, &out, &specular);

  out.metered_gain = sensor_.MeteredGain(out.radiance);
  const double gain = req.exposure_gain > 0.0 ? req.exposure_gain : out.metered_gain;
  sensor_.Apply(out.radiance, gain, options_.seed, req.frame_index, &out);
  MarkGlints(specular, out.radiance, options_.glint_threshold / static_cast<float>(gain),
             options_.num_threads, &out.glint);
}

std::optional<double> Renderer::CastRay(const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& direction) const {
  std::vector<RTCRayHit> ray(1);
  InitRay(&ray[0], origin.cast<float>(), direction.normalized().cast<float>(), 0.0f,
          kInf);
  impl_->Intersect(&ray, false);
  if (ray[0].hit.geomID == kNoHit) return std::nullopt;
  return static_cast<double>(ray[0].ray.tfar);
}

double Renderer::DistanceToGeometry(const Eigen::Vector3d& point,
                                    double max_distance_m) const {
  return impl_->bvh.DistanceToGeometry(point.cast<float>(),
                                       static_cast<float>(max_distance_m));
}

}  // namespace ptisim::sim
