#pragma once
// The scene: triangle meshes with materials, textures, and the ids the
// ground truth needs. Procedural generators (tower_builder.h) and glTF import
// (gltf_io.h) produce it; the renderer and the exporters consume it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ptisim::sim {

// Semantic class of a triangle; 0 is reserved for sky (no hit).
enum class ObjectClass : uint8_t {
  kSky = 0,
  kInsulator = 1,
  kTower = 2,
  kConductor = 3,
  kFitting = 4,  // clamps, link fittings, dampers
  kGround = 5,
  kBackground = 6,
};
constexpr int kNumObjectClasses = 7;

// Largest instance id: instance masks are 16-bit (CV_16UC1); 0 is the sky.
constexpr uint32_t kMaxInstanceId = 65535;
// Most triangles a scene may have: the memory bound the builders and glTF
// import check before they add geometry.
constexpr size_t kMaxSceneTriangles = 10'000'000;

// Lower-case name ("insulator", "tower", ...).
const char* ObjectClassName(ObjectClass c);
// Parses a lower-case name; false when unknown.
bool ParseObjectClass(const std::string& name, ObjectClass* out);

// An 8-bit sRGB texture, row-major, 3 channels, with a mip chain built by
// BuildMips() for filtered lookups (averaged in linear light, stored as sRGB
// bytes: a quarter of the memory traffic of floats).
struct Texture {
  std::string name;
  int width = 0;
  int height = 0;
  std::vector<uint8_t> srgb;  // width * height * 3, row 0 at the top (v = 0)

  // Mip level i: sRGB bytes, level 0 is the full image.
  struct Level {
    int width = 0, height = 0;
    std::vector<uint8_t> srgb;  // width * height * 3
  };
  std::vector<Level> mips;

  // Fills `mips` from `srgb` (box-filtered in linear light down to 1x1).
  void BuildMips();
};

// sRGB byte to linear light, as a 256-entry table.
const float* SrgbToLinearTable();
// Linear light in [0, 1] to the nearest sRGB byte.
uint8_t LinearToSrgbByte(float linear);

// Metallic-roughness material, as glTF 2.0 defines it. Glazed ceramic is a
// dielectric with low roughness, galvanised steel a metal with medium
// roughness; shading is GGX with Schlick's Fresnel (sim/render/shading.h).
struct Material {
  std::string name;
  Eigen::Vector3f base_color{0.5f, 0.5f, 0.5f};  // linear RGB, multiplies texture
  int base_color_texture = -1;                   // index into Scene::textures, -1: none
  float metallic = 0.0f;                         // 0 dielectric .. 1 metal
  float roughness = 0.8f;                        // perceptual roughness, GGX alpha = r^2
  float specular = 0.5f;  // dielectric reflectance control: F0 = 0.08 * specular
};

// One triangle mesh: a single instance of a single class and material.
struct Mesh {
  std::string name;
  uint32_t instance_id = 0;  // 0 is reserved for sky; every component has its own
  ObjectClass object_class = ObjectClass::kBackground;
  int material = 0;                        // index into Scene::materials
  std::vector<Eigen::Vector3f> positions;  // world ENU, metres
  std::vector<Eigen::Vector3f> normals;    // per vertex, unit; empty: flat shading
  std::vector<Eigen::Vector2f> uvs;        // per vertex; empty: no texture
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, counter-clockwise outside
};

// A physical component with ground truth: one instance id.
struct Component {
  uint32_t instance_id = 0;
  std::string name;  // e.g. "insulator_left"
  ObjectClass object_class = ObjectClass::kBackground;
  Eigen::Vector3d centroid_enu = Eigen::Vector3d::Zero();  // area-weighted, metres
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         // principal axis, unit
  double length_m = 0.0;                                   // extent along the axis
};

// WGS84 position of the scene's ENU origin (the tower base centre).
struct GeodeticAnchor {
  double latitude_deg = 30.5284;    // degrees north
  double longitude_deg = 114.3566;  // degrees east
  double altitude_m = 40.0;         // ellipsoidal height, metres
  double heading_deg = 90.0;        // crossarm direction, clockwise from north (90: east)
};

struct Scene {
  std::string name;
  GeodeticAnchor anchor;
  std::vector<Texture> textures;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Component> components;  // from ComputeComponents()

  // Adds a material and returns its index.
  int AddMaterial(const Material& m);
  // Total number of triangles over all meshes.
  size_t TriangleCount() const;
  // Highest instance id in use (0 when empty).
  uint32_t MaxInstanceId() const;
};

// Recomputes Scene::components from the meshes: one per instance id (ground,
// background and sky excluded), with area-weighted centroid and PCA axis.
// The component name is the name of the instance's first mesh.
void ComputeComponents(Scene* scene);

}  // namespace ptisim::sim
