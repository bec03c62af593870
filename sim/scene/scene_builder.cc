#include "sim/scene/scene_builder.h"

#include <cmath>
#include <filesystem>

#include <Eigen/Geometry>

#include "sim/scene/gltf_io.h"
#include "sim/scene/scene_assembler.h"

namespace ptisim::sim {
namespace {

// Tower frame (crossarms along x) to ENU: the crossarm direction is
// `heading_deg` clockwise from north, so heading 90 keeps x east.
Eigen::Matrix3f EnuFromTower(double heading_deg) {
  const double yaw = (90.0 - heading_deg) * M_PI / 180.0;
  return Eigen::AngleAxisf(static_cast<float>(yaw), Eigen::Vector3f::UnitZ())
      .toRotationMatrix();
}

void ImportModels(const SceneSpec& spec, Scene* scene) {
  const std::filesystem::path base = std::filesystem::path(spec.file).parent_path();
  for (const ModelSpec& model : spec.models) {
    GltfImportOptions options;
    Eigen::Affine3d placement =
        Eigen::Translation3d(model.position) *
        Eigen::AngleAxisd(model.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
        Eigen::Scaling(model.scale);
    options.world_from_model = placement.matrix();
    ParseObjectClass(model.object_class, &options.default_class);
    const std::filesystem::path path = std::filesystem::path(model.path).is_absolute()
                                           ? std::filesystem::path(model.path)
                                           : base / model.path;
    ImportGltf(path.string(), options, scene);
  }
}

}  // namespace

Scene BuildScene(const SceneSpec& spec, uint64_t seed) {
  Scene scene;
  scene.name = spec.name;
  scene.anchor = spec.anchor;
  SceneAssembler assembler(&scene, seed);
  AddTower(spec, &assembler);
  AddStands(spec, &assembler);
  AddGround(spec, &assembler);
  AddBackground(spec, &assembler);
  assembler.Finish();
  ImportModels(spec, &scene);

  const Eigen::Matrix3f enu_from_tower = EnuFromTower(spec.anchor.heading_deg);
  if (!enu_from_tower.isIdentity(1e-7f)) {
    for (Mesh& mesh : scene.meshes) {
      for (Eigen::Vector3f& p : mesh.positions) p = enu_from_tower * p;
      for (Eigen::Vector3f& n : mesh.normals) n = enu_from_tower * n;
    }
  }
  ComputeComponents(&scene);
  return scene;
}

}  // namespace ptisim::sim
