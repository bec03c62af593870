#pragma once
// Appends primitive shapes to a Mesh: quads, boxes, angle-steel members,
// cylinders, surfaces of revolution and tubes along curves. Texture
// coordinates are in metres divided by `uv_tile_m`, so textures keep the same
// physical scale on every surface.

#include <vector>

#include <Eigen/Core>

#include "sim/scene/scene.h"

namespace ptisim::sim {

class MeshBuilder {
 public:
  // Builds into `mesh` (not owned; must outlive the builder).
  // `uv_tile_m` is how many metres one texture repeat spans.
  explicit MeshBuilder(Mesh* mesh, float uv_tile_m = 1.0f)
      : mesh_(mesh), uv_tile_m_(uv_tile_m) {}

  // Planar quad p0 p1 p2 p3 (counter-clockwise seen from the front).
  void AddQuad(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
               const Eigen::Vector3f& p2, const Eigen::Vector3f& p3);
  // Axis-aligned box from `lo` to `hi` (all six faces, outward).
  void AddBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);
  // Box with centre, half extents and rotation about +z (degrees).
  void AddOrientedBox(const Eigen::Vector3f& centre, const Eigen::Vector3f& half_extent,
                      float yaw_deg);
  // Equal-leg angle-steel member (L section) from a to b: leg width and
  // thickness in metres; `outward` chooses where the L's heel points.
  void AddAngleMember(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float leg_m,
                      float thickness_m, const Eigen::Vector3f& outward);
  // Closed cylinder from a to b.
  void AddCylinder(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius_m,
                   int segments = 12, bool caps = true);
  // Surface of revolution about the axis from `origin` along unit `axis`.
  // `profile` holds (radius, distance along axis) points in order; smooth
  // normals follow the profile; consecutive equal points make a crease.
  void AddLathe(const Eigen::Vector3f& origin, const Eigen::Vector3f& axis,
                const std::vector<Eigen::Vector2f>& profile, int segments);
  // Tube of constant radius along a polyline (conductors, wires).
  void AddTube(const std::vector<Eigen::Vector3f>& path, float radius_m,
               int segments = 8);

 private:
  int AddVertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n,
                const Eigen::Vector2f& uv);
  void AddTriangle(int a, int b, int c);

  Mesh* mesh_;
  float uv_tile_m_;
};

// A float point from double coordinates (builders compute in double).
inline Eigen::Vector3f Vec3f(double x, double y, double z) {
  return Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y),
                         static_cast<float>(z));
}

// A unit vector perpendicular to `v`.
Eigen::Vector3f AnyPerpendicular(const Eigen::Vector3f& v);

// Points of a catenary hanging between a and b with mid-span sag (metres).
std::vector<Eigen::Vector3f> CatenaryPoints(const Eigen::Vector3f& a,
                                            const Eigen::Vector3f& b, float sag_m,
                                            int samples);

}  // namespace ptisim::sim
