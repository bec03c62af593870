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

void Texture::BuildMips() {
  mips.clear();
  Level base;
  base.width = width;
  base.height = height;
  base.rgb.resize(static_cast<size_t>(width) * height * 3);
  float lut[256];
  for (int i = 0; i < 256; ++i) lut[i] = SrgbToLinear(static_cast<uint8_t>(i));
  for (size_t i = 0; i < base.rgb.size(); ++i) base.rgb[i] = lut[srgb[i]];
  mips.push_back(std::move(base));
  while (mips.back().width > 1 || mips.back().height > 1) {
    const Level& src = mips.back();
    Level dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.rgb.resize(static_cast<size_t>(dst.width) * dst.height * 3);
    for (int y = 0; y < dst.height; ++y) {
      for (int x = 0; x < dst.width; ++x) {
        for (int c = 0; c < 3; ++c) {
          float sum = 0.0f;
          int n = 0;
          for (int dy = 0; dy < 2; ++dy) {
            for (int dx = 0; dx < 2; ++dx) {
              const int sx = std::min(2 * x + dx, src.width - 1);
              const int sy = std::min(2 * y + dy, src.height - 1);
              sum += src.rgb[(static_cast<size_t>(sy) * src.width + sx) * 3 + c];
              ++n;
            }
          }
          dst.rgb[(static_cast<size_t>(y) * dst.width + x) * 3 + c] = sum / n;
        }
      }
    }
    mips.push_back(std::move(dst));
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
    if (c.axis.z() < -1e-9 || (std::abs(c.axis.z()) <= 1e-9 && c.axis.x() < 0)) c.axis = -c.axis;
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
