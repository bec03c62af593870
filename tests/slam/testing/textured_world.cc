#include "tests/slam/testing/textured_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "slam/core/check.h"

namespace ptisim::slam::synthetic {

bool TextureOptions::Check() const {
  return texels_per_m > 0 && fine_sigma_texels > 0 && coarse_sigma_texels > 0 &&
         noise_std > 0 && blobs_per_m2 >= 0 && min_blob_m > 0 &&
         min_blob_m <= max_blob_m && edge_sigma_texels > 0;
}

namespace {

// Zero-mean Gaussian noise blurred by `sigma_texels`, rescaled to `std`.
cv::Mat NoiseLayer(int width_px, int height_px, double sigma_texels, double std,
                   Rng* rng) {
  cv::Mat noise(height_px, width_px, CV_32FC1);
  for (int y = 0; y < height_px; ++y) {
    float* row = noise.ptr<float>(y);
    for (int x = 0; x < width_px; ++x) row[x] = static_cast<float>(rng->Normal());
  }
  cv::GaussianBlur(noise, noise, cv::Size(), sigma_texels, sigma_texels,
                   cv::BORDER_REFLECT);
  cv::Scalar mean, deviation;
  cv::meanStdDev(noise, mean, deviation);
  noise = (noise - mean[0]) * (std / std::max(deviation[0], 1e-9));
  return noise;
}

// A rotated rectangle or a disc of grey `value`, centre and size in texels.
void DrawBlob(cv::Mat* texture, const cv::Point2d& centre, double size, double value,
              Rng* rng) {
  const cv::Scalar colour(value);
  if (rng->Uniform() < 0.6) {
    // Rectangles: their corners are what FAST responds to most.
    const double angle = rng->Uniform(0.0, M_PI);
    const double half_w = 0.5 * size, half_h = 0.5 * size * rng->Uniform(0.4, 1.0);
    const cv::Point2d a(std::cos(angle), std::sin(angle)), b(-a.y, a.x);
    constexpr int kShift = 4;  // sub-texel corner positions
    constexpr double kScale = 1 << kShift;
    cv::Point corners[4];
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d p = centre + sx[i] * half_w * a + sy[i] * half_h * b;
      corners[i] = cv::Point(static_cast<int>(std::lround(p.x * kScale)),
                             static_cast<int>(std::lround(p.y * kScale)));
    }
    cv::fillConvexPoly(*texture, corners, 4, colour, cv::LINE_8, kShift);
  } else {
    cv::circle(*texture,
               cv::Point(static_cast<int>(centre.x), static_cast<int>(centre.y)),
               std::max(1, static_cast<int>(0.5 * size)), colour, cv::FILLED, cv::LINE_8);
  }
}

}  // namespace

cv::Mat MakeTexture(int width_px, int height_px, const TextureOptions& options,
                    Rng* rng) {
  PTISIM_CHECK(options.Check() && width_px > 1 && height_px > 1);
  cv::Mat texture(height_px, width_px, CV_32FC1, cv::Scalar(128.0));
  texture +=
      NoiseLayer(width_px, height_px, options.fine_sigma_texels, options.noise_std, rng);
  texture += NoiseLayer(width_px, height_px, options.coarse_sigma_texels,
                        options.noise_std, rng);
  const double area_m2 =
      width_px * height_px / (options.texels_per_m * options.texels_per_m);
  const int blobs = static_cast<int>(std::lround(options.blobs_per_m2 * area_m2));
  for (int i = 0; i < blobs; ++i) {
    const cv::Point2d centre(rng->Uniform(0.0, width_px), rng->Uniform(0.0, height_px));
    const double size =
        rng->Uniform(options.min_blob_m, options.max_blob_m) * options.texels_per_m;
    const double value =
        rng->Uniform() < 0.5 ? rng->Uniform(10, 50) : rng->Uniform(205, 245);
    DrawBlob(&texture, centre, size, value, rng);
  }
  cv::GaussianBlur(texture, texture, cv::Size(), options.edge_sigma_texels,
                   options.edge_sigma_texels, cv::BORDER_REFLECT);
  cv::min(texture, 255.0, texture);
  cv::max(texture, 0.0, texture);
  return texture;
}

TexturedWorld::TexturedWorld(const Options& options)
    : options_(options), rng_(options.seed) {
  PTISIM_CHECK(options_.Check());
}

int TexturedWorld::AddQuad(const Eigen::Vector3d& origin_m,
                           const Eigen::Vector3d& u_edge_m,
                           const Eigen::Vector3d& v_edge_m, int label, double shade) {
  return AppendQuad(origin_m, u_edge_m, v_edge_m, label, shade, /*new_group=*/true);
}

int TexturedWorld::AppendQuad(const Eigen::Vector3d& origin_m,
                              const Eigen::Vector3d& u_edge_m,
                              const Eigen::Vector3d& v_edge_m, int label, double shade,
                              bool new_group) {
  // Perpendicular edges make (s, t) two dot products (see CastRay).
  PTISIM_CHECK(u_edge_m.norm() > 0 && v_edge_m.norm() > 0 &&
               std::abs(u_edge_m.normalized().dot(v_edge_m.normalized())) < 1e-9);
  TexturedQuad quad;
  quad.origin_m = origin_m;
  quad.u_edge_m = u_edge_m;
  quad.v_edge_m = v_edge_m;
  const double texels_per_m = options_.texture.texels_per_m;
  const int width_px =
      std::max(2, static_cast<int>(std::ceil(u_edge_m.norm() * texels_per_m)));
  const int height_px =
      std::max(2, static_cast<int>(std::ceil(v_edge_m.norm() * texels_per_m)));
  quad.texture = MakeTexture(width_px, height_px, options_.texture, &rng_);
  quad.shade = shade;
  quad.label = label;
  quads_.push_back(std::move(quad));
  planes_.push_back({u_edge_m.cross(v_edge_m), u_edge_m / u_edge_m.squaredNorm(),
                     v_edge_m / v_edge_m.squaredNorm()});

  const Eigen::Vector3d far = origin_m + u_edge_m + v_edge_m;
  const Eigen::Vector3d lo = origin_m.cwiseMin(far), hi = origin_m.cwiseMax(far);
  const int index = static_cast<int>(quads_.size()) - 1;
  if (new_group || groups_.empty()) {
    groups_.push_back({lo, hi, index, 1});
  } else {
    QuadGroup& group = groups_.back();
    group.lo_m = group.lo_m.cwiseMin(lo);
    group.hi_m = group.hi_m.cwiseMax(hi);
    ++group.count;
  }
  return index;
}

void TexturedWorld::AddBox(const Eigen::Vector3d& centre_m, const Eigen::Vector3d& size_m,
                           int label) {
  const Eigen::Vector3d lo = centre_m - 0.5 * size_m;
  const Eigen::Vector3d ex(size_m.x(), 0, 0), ey(0, size_m.y(), 0), ez(0, 0, size_m.z());
  // Shading by face orientation, so that box edges show against each other.
  AppendQuad(lo, ex, ey, label, 0.55, /*new_group=*/true);  // bottom
  AppendQuad(lo + ez, ex, ey, label, 1.0, false);           // top
  AppendQuad(lo, ex, ez, label, 0.9, false);                // -y (faces the arc)
  AppendQuad(lo + ey, ex, ez, label, 0.6, false);           // +y
  AppendQuad(lo, ey, ez, label, 0.75, false);               // -x
  AppendQuad(lo + ex, ey, ez, label, 0.8, false);           // +x
}

namespace {

// Slab test (Kay and Kajiya 1986): does the ray enter the box [lo, hi]
// before `max_distance`? Bounds are padded: faces lie on them.
bool RayHitsBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& inverse_direction,
                const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                double max_distance) {
  constexpr double kPad = 1e-9;
  double enter = 0.0, leave = max_distance;
  for (int a = 0; a < 3; ++a) {
    double t0 = (lo[a] - kPad - origin[a]) * inverse_direction[a];
    double t1 = (hi[a] + kPad - origin[a]) * inverse_direction[a];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
    if (enter > leave) return false;
  }
  return true;
}

}  // namespace

std::optional<RayHit> TexturedWorld::CastRay(const Eigen::Vector3d& origin_m,
                                             const Eigen::Vector3d& direction) const {
  std::optional<RayHit> best;
  double best_distance = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d inverse_direction = direction.cwiseInverse();  // inf is fine
  for (const QuadGroup& group : groups_) {
    if (group.count > 1 &&
        !RayHitsBox(origin_m, inverse_direction, group.lo_m, group.hi_m, best_distance)) {
      continue;
    }
    for (int i = group.first; i < group.first + group.count; ++i) {
      const TexturedQuad& q = quads_[static_cast<size_t>(i)];
      const QuadPlane& plane = planes_[static_cast<size_t>(i)];
      // Ray-plane intersection: (origin + d * direction - q.origin) . n = 0.
      const double denominator = plane.normal.dot(direction);
      if (std::abs(denominator) < 1e-12) continue;
      const double distance = plane.normal.dot(q.origin_m - origin_m) / denominator;
      if (distance <= 1e-9 || distance >= best_distance) continue;
      const Eigen::Vector3d local = origin_m + distance * direction - q.origin_m;
      const double s = local.dot(plane.u_dual), t = local.dot(plane.v_dual);
      if (s < 0 || s > 1 || t < 0 || t > 1) continue;
      best_distance = distance;
      best = RayHit{distance, i, s, t};
    }
  }
  return best;
}

double TexturedWorld::Sample(const RayHit& hit) const {
  const TexturedQuad& q = quads_[static_cast<size_t>(hit.quad)];
  const double x = hit.s * (q.texture.cols - 1), y = hit.t * (q.texture.rows - 1);
  const int x0 = std::min(static_cast<int>(x), q.texture.cols - 2);
  const int y0 = std::min(static_cast<int>(y), q.texture.rows - 2);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = q.texture.ptr<float>(y0);
  const float* r1 = q.texture.ptr<float>(y0 + 1);
  const double value = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
                       fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return q.shade * value;
}

namespace {

// Calls `f(x, y, direction_cam, hit)` for every pixel's ray.
template <typename F>
void ForEachRay(const TexturedWorld& world, const Camera& camera,
                const Rigid3d& world_from_cam, F f) {
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d direction_cam =
          camera.CamFromImg(Eigen::Vector2d(x, y)).normalized();
      f(x, y, direction_cam,
        world.CastRay(world_from_cam.translation,
                      world_from_cam.rotation * direction_cam));
    }
  }
}

}  // namespace

cv::Mat TexturedWorld::RenderGray(const Camera& camera,
                                  const Rigid3d& world_from_cam) const {
  cv::Mat gray(camera.height, camera.width, CV_8UC1);
  ForEachRay(*this, camera, world_from_cam,
             [&](int x, int y, const Eigen::Vector3d&, const std::optional<RayHit>& hit) {
               const double value = hit ? Sample(*hit) : options_.background;
               gray.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(value);
             });
  return gray;
}

cv::Mat TexturedWorld::RenderMask(const Camera& camera, const Rigid3d& world_from_cam,
                                  int label) const {
  cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  ForEachRay(*this, camera, world_from_cam,
             [&](int x, int y, const Eigen::Vector3d&, const std::optional<RayHit>& hit) {
               if (hit && quads_[static_cast<size_t>(hit->quad)].label == label)
                 mask.at<uint8_t>(y, x) = 255;
             });
  return mask;
}

cv::Mat TexturedWorld::RenderDepth(const Camera& camera,
                                   const Rigid3d& world_from_cam) const {
  cv::Mat depth(camera.height, camera.width, CV_64FC1, cv::Scalar(0.0));
  ForEachRay(*this, camera, world_from_cam,
             [&](int x, int y, const Eigen::Vector3d& direction_cam,
                 const std::optional<RayHit>& hit) {
               if (hit) depth.at<double>(y, x) = hit->distance_m * direction_cam.z();
             });
  return depth;
}

TexturedWorld InspectionScene(uint64_t seed) {
  TexturedWorld::Options options;
  options.seed = seed;
  TexturedWorld world(options);
  world.AddQuad({-5, 4, 0}, {10, 0, 0}, {0, 0, 4});            // back wall
  world.AddQuad({-5, -2, 0}, {10, 0, 0}, {0, 6, 0}, 0, 0.85);  // floor
  world.AddBox({-1.3, 2.8, 0.4}, {0.9, 0.9, 0.8});
  world.AddBox({1.4, 2.2, 0.3}, {0.8, 0.7, 0.6});
  // The insulator hangs clear of the floor so its mask stays off the image
  // border over the whole arc (border RoIs are not positioned). Its depth
  // must stay above 0.53 x the keyframes' median depth (dominated by the
  // wall), the near end of the direct-depth search's prior
  // (slam/semantic/direct_depth.h): at y = 1, 2 m against a 4.8 m median,
  // every estimate converged on the wrong surface.
  world.AddBox(InsulatorCentreM(), {0.25, 0.25, 0.9}, kInsulatorLabel);
  return world;
}

Eigen::Vector3d InsulatorCentreM() { return {0.3, 1.8, 1.0}; }

bool ArcOptions::Check() const {
  return radius_m > 0 && frames >= 2 && rate_hz > 0 && start_deg != end_deg;
}

Camera SmallCamera() {
  Camera camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = camera.fy = 260.0;
  camera.cx = 159.5;
  camera.cy = 119.5;
  return camera;
}

std::vector<StampedPose> ArcTrajectory(const ArcOptions& options) {
  PTISIM_CHECK(options.Check());
  std::vector<StampedPose> poses;
  for (int k = 0; k < options.frames; ++k) {
    const double f = static_cast<double>(k) / (options.frames - 1);
    const double azimuth =
        (options.start_deg + f * (options.end_deg - options.start_deg)) * M_PI / 180.0;
    const Eigen::Vector3d eye(
        options.target_m.x() + options.radius_m * std::sin(azimuth),
        options.target_m.y() - options.radius_m * std::cos(azimuth),
        options.height_m + options.height_swing_m * std::sin(2.0 * M_PI * f));
    const TimestampNs t_ns =
        options.start_ns + SecondsToNs(static_cast<double>(k) / options.rate_hz);
    poses.push_back({t_ns, LookAt(eye, options.target_m)});
  }
  return poses;
}

}  // namespace ptisim::slam::synthetic
