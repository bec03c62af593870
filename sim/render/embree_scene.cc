#include "sim/render/embree_scene.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

void ErrorCallback(void*, RTCError code, const char* message) {
  PTISIM_CHECK(false) << "Embree error " << static_cast<int>(code) << ": " << message;
}

struct PointQueryData {
  const Scene* scene;
  float best;
};

bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const Mesh& mesh = data->scene->meshes[args->geomID];
  const Eigen::Vector3i& tri = mesh.triangles[args->primID];
  const Eigen::Vector3f p(args->query->x, args->query->y, args->query->z);
  const Eigen::Vector3f q = ClosestPointOnTriangle(
      p, mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]]);
  const float d = (q - p).norm();
  if (d < data->best) {
    data->best = d;
    args->query->radius = d;  // shrink the search
    return true;
  }
  return false;
}

}  // namespace

Eigen::Vector3f ClosestPointOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                       const Eigen::Vector3f& b,
                                       const Eigen::Vector3f& c) {
  // Voronoi regions of the vertices, edges and face, in barycentric terms.
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

EmbreeScene::EmbreeScene(const Scene& scene) : source_(scene) {
  device_ = rtcNewDevice(nullptr);
  PTISIM_CHECK(device_ != nullptr) << "cannot create an Embree device";
  rtcSetDeviceErrorFunction(device_, ErrorCallback, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  triangles_.resize(scene.meshes.size());
  for (unsigned id = 0; id < scene.meshes.size(); ++id) {
    const Mesh& mesh = scene.meshes[id];
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree reads 16 bytes per float3 vertex: the shared buffer it allocates
    // is padded for that.
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      vertices[3 * i + 0] = mesh.positions[i].x();
      vertices[3 * i + 1] = mesh.positions[i].y();
      vertices[3 * i + 2] = mesh.positions[i].z();
    }
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    std::vector<TriangleInfo>& info = triangles_[id];
    info.resize(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Eigen::Vector3i& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) indices[3 * t + k] = static_cast<unsigned>(tri[k]);
      const float area =
          0.5f * (mesh.positions[tri[1]] - mesh.positions[tri[0]])
                     .cross(mesh.positions[tri[2]] - mesh.positions[tri[0]])
                     .norm();
      if (!mesh.uvs.empty() && area > 0) {
        const Eigen::Vector2f e1 = mesh.uvs[tri[1]] - mesh.uvs[tri[0]];
        const Eigen::Vector2f e2 = mesh.uvs[tri[2]] - mesh.uvs[tri[0]];
        const float uv_area = 0.5f * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
        info[t].uv_per_m = std::sqrt(uv_area / area);
      }
      if (!mesh.normals.empty() && area > 0) {
        const Eigen::Vector3f face =
            (mesh.positions[tri[1]] - mesh.positions[tri[0]])
                .cross(mesh.positions[tri[2]] - mesh.positions[tri[0]])
                .normalized();
        bool flat = true;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3f& n = mesh.normals[tri[k]];
          flat = flat && std::abs(n.dot(face)) > 1.0f - 1e-6f &&
                 std::abs(n.norm() - 1.0f) < 1e-5f;
        }
        info[t].flat = flat;
      }
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, id);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(scene_);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

float EmbreeScene::DistanceToGeometry(const Eigen::Vector3f& p,
                                      float max_distance) const {
  RTCPointQuery query;
  query.x = p.x();
  query.y = p.y();
  query.z = p.z();
  query.radius = max_distance;
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  PointQueryData data{&source_, max_distance};
  rtcPointQuery(scene_, &query, &context, PointQueryCallback, &data);
  return data.best;
}

}  // namespace ptisim::sim
