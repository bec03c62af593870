#include "sim/scene/scene.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace ptisim::sim {
namespace {

constexpr const char* kClassNames[kNumObjectClasses] = {
    "sky", "insulator", "tower", "conductor", "fitting", "ground", "background"};

float SrgbToLinear(uint8_t v) {
  const float c = v / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace

const char* ObjectClassName(ObjectClass c) {
  const int i = static_cast<int>(c);
  return (i >= 0 && i < kNumObjectClasses) ? kClassNames[i] : "unknown";
}

bool ParseObjectClass(const std::string& name, ObjectClass* out) {
  for (int i = 0; i < kNumObjectClasses; ++i) {
    if (name == kClassNames[i]) {
      *out = static_cast<ObjectClass>(i);
      return true;
    }
  }
  return false;
}

const float* SrgbToLinearTable() {
  static const auto* table = [] {
    auto* t = new float[256];
    for (int i = 0; i < 256; ++i) t[i] = SrgbToLinear(static_cast<uint8_t>(i));
    return t;
  }();
  return table;
}

uint8_t LinearToSrgbByte(float linear) {
  // A 16-bit-indexed table of nearest bytes; linear steps of 1.5e-5 resolve
  // even the darkest sRGB codes (byte 1 is 3e-4).
  static const auto* table = [] {
    const float* to_linear = SrgbToLinearTable();
    auto* t = new uint8_t[65536];
    int byte = 0;
    for (int i = 0; i < 65536; ++i) {
      const float v = i / 65535.0f;
      while (byte < 255 && to_linear[byte + 1] - v < v - to_linear[byte]) ++byte;
      t[i] = static_cast<uint8_t>(byte);
    }
    return t;
  }();
  const float clamped = std::clamp(linear, 0.0f, 1.0f);
  return table[static_cast<int>(clamped * 65535.0f + 0.5f)];
}

void Texture::BuildMips() {
  mips.clear();
  const float* to_linear = SrgbToLinearTable();
  Level base;
  base.width = width;
  base.height = height;
  base.srgb = srgb;
  mips.push_back(std::move(base));
  // Average in linear light; each level is encoded back to bytes.
  int w = width, h = height;
  std::vector<float> level(srgb.size());
  for (size_t i = 0; i < srgb.size(); ++i) level[i] = to_linear[srgb[i]];
  while (w > 1 || h > 1) {
    const int dw = std::max(1, w / 2), dh = std::max(1, h / 2);
    std::vector<float> next(static_cast<size_t>(dw) * dh * 3);
    for (int y = 0; y < dh; ++y) {
      for (int x = 0; x < dw; ++x) {
        for (int c = 0; c < 3; ++c) {
          float sum = 0.0f;
          for (int dy = 0; dy < 2; ++dy) {
            for (int dx = 0; dx < 2; ++dx) {
              const int sx = std::min(2 * x + dx, w - 1),
                        sy = std::min(2 * y + dy, h - 1);
              sum += level[(static_cast<size_t>(sy) * w + sx) * 3 + c];
            }
          }
          next[(static_cast<size_t>(y) * dw + x) * 3 + c] = 0.25f * sum;
        }
      }
    }
    Level dst;
    dst.width = dw;
    dst.height = dh;
    dst.srgb.resize(next.size());
    for (size_t i = 0; i < next.size(); ++i) dst.srgb[i] = LinearToSrgbByte(next[i]);
    mips.push_back(std::move(dst));
    level = std::move(next);
    w = dw;
    h = dh;
  }
}

int Scene::AddMaterial(const Material& m) {
  materials.push_back(m);
  return static_cast<int>(materials.size()) - 1;
}

size_t Scene::TriangleCount() const {
  size_t n = 0;
  for (const Mesh& m : meshes) n += m.triangles.size();
  return n;
}

uint32_t Scene::MaxInstanceId() const {
  uint32_t id = 0;
  for (const Mesh& m : meshes) id = std::max(id, m.instance_id);
  return id;
}

void ComputeComponents(Scene* scene) {
  struct Accumulator {
    std::string name;
    ObjectClass object_class;
    double area = 0.0;
    Eigen::Vector3d weighted_sum = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> points;  // triangle centroids, for the axis
    std::vector<double> weights;
  };
  std::vector<Accumulator> by_id(scene->MaxInstanceId() + 1);
  std::vector<bool> seen(by_id.size(), false);
  for (const Mesh& mesh : scene->meshes) {
    if (mesh.object_class == ObjectClass::kGround ||
        mesh.object_class == ObjectClass::kBackground ||
        mesh.object_class == ObjectClass::kSky || mesh.instance_id == 0) {
      continue;
    }
    Accumulator& acc = by_id[mesh.instance_id];
    if (!seen[mesh.instance_id]) {
      acc.name = mesh.name;
      acc.object_class = mesh.object_class;
      seen[mesh.instance_id] = true;
    }
    for (const Eigen::Vector3i& tri : mesh.triangles) {
      const Eigen::Vector3d a = mesh.positions[tri[0]].cast<double>();
      const Eigen::Vector3d b = mesh.positions[tri[1]].cast<double>();
      const Eigen::Vector3d c = mesh.positions[tri[2]].cast<double>();
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const Eigen::Vector3d centre = (a + b + c) / 3.0;
      acc.area += area;
      acc.weighted_sum += area * centre;
      acc.points.push_back(centre);
      acc.weights.push_back(area);
    }
  }
  scene->components.clear();
  for (uint32_t id = 0; id < by_id.size(); ++id) {
    const Accumulator& acc = by_id[id];
    if (!seen[id] || acc.area <= 0.0) continue;
    Component c;
    c.instance_id = id;
    c.name = acc.name;
    c.object_class = acc.object_class;
    c.centroid_enu = acc.weighted_sum / acc.area;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < acc.points.size(); ++i) {
      const Eigen::Vector3d d = acc.points[i] - c.centroid_enu;
      cov += acc.weights[i] * d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    c.axis = eig.eigenvectors().col(2).normalized();
    // A stable sign: the axis points up, or east when horizontal.
    if (c.axis.z() < -1e-9 || (std::abs(c.axis.z()) <= 1e-9 && c.axis.x() < 0))
      c.axis = -c.axis;
    double lo = 0.0, hi = 0.0;
    for (const Eigen::Vector3d& p : acc.points) {
      const double s = (p - c.centroid_enu).dot(c.axis);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    c.length_m = hi - lo;
    scene->components.push_back(std::move(c));
  }
}

}  // namespace ptisim::sim
