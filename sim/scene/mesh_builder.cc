#include "sim/scene/mesh_builder.h"

#include <cmath>

#include <Eigen/Geometry>

#include "slam/core/check.h"

namespace ptisim::sim {

Eigen::Vector3f AnyPerpendicular(const Eigen::Vector3f& v) {
  const Eigen::Vector3f helper =
      std::abs(v.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  return v.cross(helper).normalized();
}

int MeshBuilder::AddVertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n,
                           const Eigen::Vector2f& uv) {
  mesh_->positions.push_back(p);
  mesh_->normals.push_back(n);
  mesh_->uvs.push_back(uv);
  return static_cast<int>(mesh_->positions.size()) - 1;
}

void MeshBuilder::AddTriangle(int a, int b, int c) {
  mesh_->triangles.emplace_back(a, b, c);
}

void MeshBuilder::AddQuad(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
                          const Eigen::Vector3f& p2, const Eigen::Vector3f& p3) {
  const Eigen::Vector3f n = (p1 - p0).cross(p3 - p0).normalized();
  // Planar uv: u along p0->p1, v along p0->p3, in tiles.
  const Eigen::Vector3f eu = (p1 - p0).normalized();
  const Eigen::Vector3f ev = n.cross(eu);
  const auto uv = [&](const Eigen::Vector3f& p) {
    return Eigen::Vector2f((p - p0).dot(eu) / uv_tile_m_, (p - p0).dot(ev) / uv_tile_m_);
  };
  // Offset by the world position so adjacent quads do not repeat in phase.
  const Eigen::Vector2f offset(0.37f * p0.x() + 0.11f * p0.z(),
                               0.29f * p0.y() + 0.13f * p0.z());
  const int a = AddVertex(p0, n, uv(p0) + offset);
  const int b = AddVertex(p1, n, uv(p1) + offset);
  const int c = AddVertex(p2, n, uv(p2) + offset);
  const int d = AddVertex(p3, n, uv(p3) + offset);
  AddTriangle(a, b, c);
  AddTriangle(a, c, d);
}

void MeshBuilder::AddBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  AddOrientedBox(0.5f * (lo + hi), 0.5f * (hi - lo), 0.0f);
}

void MeshBuilder::AddOrientedBox(const Eigen::Vector3f& centre,
                                 const Eigen::Vector3f& half, float yaw_deg) {
  const Eigen::Matrix3f r = Eigen::AngleAxisf(yaw_deg * static_cast<float>(M_PI) / 180.0f,
                                              Eigen::Vector3f::UnitZ())
                                .toRotationMatrix();
  const auto corner = [&](float sx, float sy, float sz) -> Eigen::Vector3f {
    return centre + r * Eigen::Vector3f(sx * half.x(), sy * half.y(), sz * half.z());
  };
  // Faces seen from outside, counter-clockwise.
  AddQuad(corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1));  // top
  AddQuad(corner(-1, 1, -1), corner(1, 1, -1), corner(1, -1, -1),
          corner(-1, -1, -1));  // bottom
  AddQuad(corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1),
          corner(-1, -1, 1));                                                       // -y
  AddQuad(corner(1, 1, -1), corner(-1, 1, -1), corner(-1, 1, 1), corner(1, 1, 1));  // +y
  AddQuad(corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(1, -1, 1));  // +x
  AddQuad(corner(-1, 1, -1), corner(-1, -1, -1), corner(-1, -1, 1),
          corner(-1, 1, 1));  // -x
}

void MeshBuilder::AddAngleMember(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                 float leg, float t, const Eigen::Vector3f& outward) {
  const Eigen::Vector3f axis = (b - a).normalized();
  // The heel of the L points along `outward` (projected off the axis); the
  // two legs run back from it at +-45 degrees.
  Eigen::Vector3f heel = outward - outward.dot(axis) * axis;
  if (heel.norm() < 1e-6f) heel = AnyPerpendicular(axis);
  heel.normalize();
  const Eigen::Vector3f side = axis.cross(heel);
  // Section polygon in (side, heel) coordinates, counter-clockwise.
  const float c = leg * 0.70710678f, tc = t * 1.41421356f;
  const std::vector<Eigen::Vector2f> section = {
      {0.0f, 0.0f},
      {c, -c},
      {c - t * 0.70710678f, -c - t * 0.70710678f},
      {0.0f, -tc},
      {-c + t * 0.70710678f, -c - t * 0.70710678f},
      {-c, -c}};
  float area2 = 0.0f;
  const int n = static_cast<int>(section.size());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2f& p = section[i];
    const Eigen::Vector2f& q = section[(i + 1) % n];
    area2 += p.x() * q.y() - q.x() * p.y();
  }
  const float orientation = area2 > 0 ? 1.0f : -1.0f;
  const auto to3d = [&](const Eigen::Vector2f& s) -> Eigen::Vector3f {
    return s.x() * side + s.y() * heel;
  };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2f s0 = section[i], s1 = section[(i + 1) % n];
    const Eigen::Vector2f d = s1 - s0;
    const Eigen::Vector3f out = orientation * to3d(Eigen::Vector2f(d.y(), -d.x()));
    Eigen::Vector3f p0 = a + to3d(s0), p1 = a + to3d(s1), p2 = b + to3d(s1),
                    p3 = b + to3d(s0);
    if ((p1 - p0).cross(p3 - p0).dot(out) < 0) {
      std::swap(p0, p1);
      std::swap(p2, p3);
    }
    AddQuad(p0, p1, p2, p3);
  }
}

void MeshBuilder::AddCylinder(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                              float radius, int segments, bool caps) {
  const float length = (b - a).norm();
  PTISIM_CHECK(length > 0.0f);
  std::vector<Eigen::Vector2f> profile;
  if (caps) {
    profile.emplace_back(0.0f, 0.0f);
    profile.emplace_back(radius, 0.0f);
  }
  profile.emplace_back(radius, 0.0f);
  profile.emplace_back(radius, length);
  if (caps) {
    profile.emplace_back(radius, length);
    profile.emplace_back(0.0f, length);
  }
  AddLathe(a, (b - a) / length, profile, segments);
}

void MeshBuilder::AddLathe(const Eigen::Vector3f& origin, const Eigen::Vector3f& axis_in,
                           const std::vector<Eigen::Vector2f>& profile, int segments) {
  PTISIM_CHECK(profile.size() >= 2 && segments >= 3);
  const Eigen::Vector3f axis = axis_in.normalized();
  const Eigen::Vector3f e1 = AnyPerpendicular(axis);
  const Eigen::Vector3f e2 = axis.cross(e1);
  // Outward normal of each profile segment in (radius, height) space: the
  // tangent rotated by -90 degrees; zero for a repeated point (a crease).
  const size_t n_seg = profile.size() - 1;
  std::vector<Eigen::Vector2f> seg_normal(n_seg, Eigen::Vector2f::Zero());
  for (size_t k = 0; k < n_seg; ++k) {
    const Eigen::Vector2f d = profile[k + 1] - profile[k];
    if (d.norm() > 1e-7f) seg_normal[k] = Eigen::Vector2f(d.y(), -d.x()).normalized();
  }
  // Normal at each end of a segment: averaged with the neighbour segment when
  // they meet at less than 50 degrees (a smooth profile), else its own
  // (a crease). Smooth normals let glazed sheds glint over a band, as real
  // curved glaze does, instead of only at one sun angle per facet.
  const float kSmoothCos = std::cos(50.0f * static_cast<float>(M_PI) / 180.0f);
  const auto end_normal = [&](size_t k, bool at_start) -> Eigen::Vector2f {
    const Eigen::Vector2f own = seg_normal[k];
    const bool has_neighbour = at_start ? k > 0 : k + 1 < n_seg;
    if (!has_neighbour) return own;
    const Eigen::Vector2f other = seg_normal[at_start ? k - 1 : k + 1];
    if (other.isZero() || own.dot(other) < kSmoothCos) return own;
    return (own + other).normalized();
  };
  float arc = 0.0f;
  for (size_t k = 0; k < n_seg; ++k) {
    if (seg_normal[k].isZero()) continue;
    const Eigen::Vector2f p = profile[k], q = profile[k + 1];
    const float seg_len = (q - p).norm();
    const Eigen::Vector2f np = end_normal(k, true), nq = end_normal(k, false);
    const int base = static_cast<int>(mesh_->positions.size());
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * static_cast<float>(M_PI) * s / segments;
      const Eigen::Vector3f radial = std::cos(phi) * e1 + std::sin(phi) * e2;
      const float u = s / static_cast<float>(segments) * 2.0f * static_cast<float>(M_PI) *
                      std::max(p.x(), q.x()) / uv_tile_m_;
      AddVertex(origin + p.x() * radial + p.y() * axis, np.x() * radial + np.y() * axis,
                {u, arc / uv_tile_m_});
      AddVertex(origin + q.x() * radial + q.y() * axis, nq.x() * radial + nq.y() * axis,
                {u, (arc + seg_len) / uv_tile_m_});
    }
    arc += seg_len;
    // Winding so the geometric normal agrees with this segment's outward side.
    const Eigen::Vector3f probe = seg_normal[k].x() * e1 + seg_normal[k].y() * axis;
    const Eigen::Vector3f& a = mesh_->positions[base];
    const Eigen::Vector3f geo =
        (mesh_->positions[base + 2] - a).cross(mesh_->positions[base + 3] - a) +
        (mesh_->positions[base + 3] - a).cross(mesh_->positions[base + 1] - a);
    const bool keep_order = geo.dot(probe) >= 0;
    for (int s = 0; s < segments; ++s) {
      const int i0 = base + 2 * s, i1 = i0 + 1, j0 = base + 2 * (s + 1), j1 = j0 + 1;
      if (keep_order) {
        AddTriangle(i0, j0, j1);
        AddTriangle(i0, j1, i1);
      } else {
        AddTriangle(i0, j1, j0);
        AddTriangle(i0, i1, j1);
      }
    }
  }
}

void MeshBuilder::AddTube(const std::vector<Eigen::Vector3f>& path, float radius,
                          int segments) {
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if ((path[i + 1] - path[i]).norm() > 1e-6f)
      AddCylinder(path[i], path[i + 1], radius, segments, false);
  }
}

std::vector<Eigen::Vector3f> CatenaryPoints(const Eigen::Vector3f& a,
                                            const Eigen::Vector3f& b, float sag_m,
                                            int samples) {
  // A parabola is within a fraction of a percent of a catenary at the sags
  // of transmission spans; it hangs `sag_m` below the chord at mid-span.
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i <= samples; ++i) {
    const float s = static_cast<float>(i) / samples;
    Eigen::Vector3f p = (1 - s) * a + s * b;
    p.z() -= 4.0f * sag_m * s * (1.0f - s);
    points.push_back(p);
  }
  return points;
}

}  // namespace ptisim::sim
