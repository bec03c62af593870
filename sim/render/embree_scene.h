#pragma once
// Internal to sim/render: the Embree device and BVH of a Scene, with the
// per-triangle data shading needs. Only .cc files include this header.

#include <vector>

#include <embree3/rtcore.h>

#include "sim/scene/scene.h"

namespace ptisim::sim {

class EmbreeScene {
 public:
  explicit EmbreeScene(const Scene& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }
  // Texture-coordinate units per metre on triangle `prim` of mesh `geom`
  // (square root of the uv-to-world area ratio), for mip selection.
  float UvPerMetre(unsigned geom, unsigned prim) const {
    return triangles_[geom][prim].uv_per_m;
  }
  // True when the triangle's three vertex normals equal its face normal
  // (planar faces): shading can use the vertex normal as it is.
  bool IsFlat(unsigned geom, unsigned prim) const { return triangles_[geom][prim].flat; }
  // Distance from `p` to the nearest triangle, at most `max_distance`.
  float DistanceToGeometry(const Eigen::Vector3f& p, float max_distance) const;

 private:
  const Scene& source_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  struct TriangleInfo {
    float uv_per_m = 0.0f;
    bool flat = false;
  };
  std::vector<std::vector<TriangleInfo>> triangles_;  // per mesh, per triangle
};

// Closest point to p on triangle (a, b, c).
Eigen::Vector3f ClosestPointOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                       const Eigen::Vector3f& b,
                                       const Eigen::Vector3f& c);

}  // namespace ptisim::sim
