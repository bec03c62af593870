#pragma once
// A tiny synthetic world for slam-only tests (no sim/): textured rectangles
// rendered per pixel by ray casting through a pinhole slam::Camera with
// bilinear texture lookup, and the exact label mask of any object by the same
// ray cast. Textures are seeded: blurred noise at two scales plus
// high-contrast blobs (rectangles, discs), so FAST finds corners at every
// pyramid level. Also the smooth camera arc the threaded-pipeline test flies.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/core/camera.h"
#include "slam/core/random.h"
#include "slam/core/sequence.h"
#include "slam/core/transform.h"

namespace ptisim::slam::synthetic {

// How textures are generated.
struct TextureOptions {
  double texels_per_m = 100.0;       // texture resolution on the surface
  double fine_sigma_texels = 1.5;    // blur of the fine noise layer
  double coarse_sigma_texels = 8.0;  // blur of the coarse noise layer
  double noise_std = 30.0;           // grey-level std of each noise layer
  double blobs_per_m2 = 30.0;        // high-contrast rectangles and discs per m^2
  double min_blob_m = 0.04;          // blob size range, metres
  double max_blob_m = 0.20;
  double edge_sigma_texels = 0.7;  // final blur: soft, anti-aliased blob edges
  // True when every field is positive and min_blob_m <= max_blob_m.
  bool Check() const;
};

// A textured rectangle: the points origin + s * u_edge + t * v_edge for
// s, t in [0, 1]; texture column along u, row along v.
struct TexturedQuad {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();   // one corner, world
  Eigen::Vector3d u_edge_m = Eigen::Vector3d::UnitX();  // first edge, world
  Eigen::Vector3d v_edge_m = Eigen::Vector3d::UnitY();  // second edge, world
  cv::Mat texture;     // CV_32FC1, grey levels in [0, 255]
  double shade = 1.0;  // brightness factor (faces of a box differ)
  int label = 0;       // object label for masks; 0 is background
};

// Where a ray first meets the world.
struct RayHit {
  double distance_m = 0.0;  // along the unit ray
  int quad = -1;            // index into TexturedWorld::quads()
  double s = 0.0, t = 0.0;  // rectangle coordinates in [0, 1]
};

// A seeded texture of `width_px` x `height_px` texels (CV_32FC1, [0, 255]).
cv::Mat MakeTexture(int width_px, int height_px, const TextureOptions& options, Rng* rng);

class TexturedWorld {
 public:
  struct Options {
    uint64_t seed = 1;        // seeds every texture
    TextureOptions texture;   // how textures look
    double background = 0.0;  // grey level of rays that hit nothing
    // True when the texture options are valid.
    bool Check() const { return texture.Check(); }
  };

  explicit TexturedWorld(const Options& options);

  // Adds a rectangle with a new texture sized for it; returns its index.
  int AddQuad(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& u_edge_m,
              const Eigen::Vector3d& v_edge_m, int label = 0, double shade = 1.0);
  // Adds an axis-aligned box (6 faces, shaded by orientation) of the given
  // centre and full edge lengths.
  void AddBox(const Eigen::Vector3d& centre_m, const Eigen::Vector3d& size_m,
              int label = 0);

  // First hit of the ray from `origin_m` along unit `direction`, if any.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin_m,
                                const Eigen::Vector3d& direction) const;
  // The 8-bit grey image seen by `camera` at `world_from_cam`.
  cv::Mat RenderGray(const Camera& camera, const Rigid3d& world_from_cam) const;
  // CV_8UC1 mask, 255 where the first surface hit has label `label`.
  cv::Mat RenderMask(const Camera& camera, const Rigid3d& world_from_cam,
                     int label) const;
  // CV_64FC1 depth (camera z, metres) of the first hit; 0 where nothing is hit.
  cv::Mat RenderDepth(const Camera& camera, const Rigid3d& world_from_cam) const;

  // Every rectangle added, in order (a box adds six).
  const std::vector<TexturedQuad>& quads() const { return quads_; }

 private:
  // What the ray cast needs of a quad, precomputed.
  struct QuadPlane {
    Eigen::Vector3d normal;  // u_edge x v_edge (not unit)
    Eigen::Vector3d u_dual;  // u_edge / |u_edge|^2: s = (p - origin) . u_dual
    Eigen::Vector3d v_dual;  // v_edge / |v_edge|^2
  };
  // Quads tested together behind one bounding box (a box's six faces).
  struct QuadGroup {
    Eigen::Vector3d lo_m, hi_m;  // axis-aligned bounds, world
    int first = 0, count = 0;    // quads_[first, first + count)
  };
  // Appends the quad to the last group (AddBox) or to a new one.
  int AppendQuad(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& u_edge_m,
                 const Eigen::Vector3d& v_edge_m, int label, double shade,
                 bool new_group);
  // Bilinear texture lookup of quad `hit.quad`, shaded.
  double Sample(const RayHit& hit) const;

  Options options_;
  Rng rng_;
  std::vector<TexturedQuad> quads_;
  std::vector<QuadPlane> planes_;  // one per quad
  std::vector<QuadGroup> groups_;
};

// Label of the insulator in InspectionScene().
constexpr int kInsulatorLabel = 1;

// The scene of the threaded-pipeline test (world z up, metres): a back wall
// 10 x 4 at y = 4 (about 5 m from the default arc), a floor, two boxes
// (3.5 - 4 m) and one slim upright "insulator" box (label kInsulatorLabel)
// hanging in front at y = 1.8 (about 2.8 m).
TexturedWorld InspectionScene(uint64_t seed);
// Centre of InspectionScene()'s insulator box (0.25 x 0.25 x 0.9 m), world.
Eigen::Vector3d InsulatorCentreM();

// The pinhole the synthetic flights fly: 320 x 240, fx = fy = 260 px (63 deg
// across), principal point at the centre.
Camera SmallCamera();

// A camera flying a horizontal arc around a target, looking at it.
struct ArcOptions {
  Eigen::Vector3d target_m = Eigen::Vector3d(0.0, 2.5, 0.9);  // looked at, world
  double radius_m = 3.5;                // horizontal distance from the target
  double height_m = 1.4;                // mean camera height
  double height_swing_m = 0.2;          // sinusoidal height change over the arc
  double start_deg = -20.0;             // azimuth from -y, degrees (0: in front)
  double end_deg = 20.0;                // arc end azimuth, degrees
  int frames = 180;                     // poses
  double rate_hz = 20.0;                // camera rate
  TimestampNs start_ns = kNsPerSecond;  // timestamp of the first pose
  // True when radius, frames (>= 2) and rate are positive and the arc is not empty.
  bool Check() const;
};

// world_from_cam of every frame, at constant angular speed.
std::vector<StampedPose> ArcTrajectory(const ArcOptions& options);

}  // namespace ptisim::slam::synthetic
