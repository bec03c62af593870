#pragma once
// glTF 2.0 import and export of the Scene. tinygltf stays in
// gltf_export.cc, gltf_import.cc and gltf_checks.cc.
//
// ExportGlb writes one node and one mesh per Scene::Mesh under a root node
// that rotates ENU z-up into glTF y-up and carries the extras marker
// {"ptisim_enu_root": true}. Node extras {"ptisim_class", "ptisim_instance"}
// and material extras {"ptisim_specular"} keep what glTF has no field for,
// so ImportGltf(ExportGlb(scene)) reproduces the scene.

#include <string>

#include <Eigen/Core>

#include "sim/scene/scene.h"

namespace ptisim::sim {

// How ImportGltf places and labels the file's content.
struct GltfImportOptions {
  // Maps the model frame (ENU metres, after the y-up conversion) into the scene.
  Eigen::Matrix4d world_from_model = Eigen::Matrix4d::Identity();
  // Class of meshes whose node has neither ptisim extras nor a class keyword
  // (insulator, tower, conductor, fitting, ground, background) in its name.
  ObjectClass default_class = ObjectClass::kBackground;
  // Prepended to the name of every imported mesh.
  std::string name_prefix;
  // Plain glTF files are y-up: convert them to ENU z-up (x east, -z north).
  // Ignored under a root node carrying the ptisim ENU marker, which is
  // always undone.
  bool y_up = true;
};

// Writes `scene` to `path` as binary glTF (.glb) with embedded PNG textures,
// atomically via path + ".tmp"; throws slam::InputError if it cannot write.
// Meshes without triangles are skipped; a mesh whose material index is out of
// range gets the glTF default material.
void ExportGlb(const Scene& scene, const std::string& path);

// Appends the meshes, materials and textures of the .gltf or .glb at `path`
// to `scene`; each primitive of a glTF mesh becomes one Mesh. Throws
// slam::InputError naming the file and the offending field on bad input,
// and on input past the limits (gltf_checks.h, scene.h): JSON nesting, URIs
// outside the file's folder, texture sizes, instance ids, triangles.
// Flat normals (unshared vertices) are computed when NORMAL is absent, except
// for nodes written by ExportGlb, whose meshes had no normals to begin with.
void ImportGltf(const std::string& path, const GltfImportOptions& options, Scene* scene);

}  // namespace ptisim::sim
