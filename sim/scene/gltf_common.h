#pragma once
// Internal to sim_scene: what glTF export (gltf_export.cc) and import
// (gltf_import.cc) share. No tinygltf here; it stays in those two files.

#include <string>

#include <Eigen/Core>

namespace ptisim::sim::gltf {

// Node extras key holding the mesh's ObjectClass name.
inline constexpr char kClassKey[] = "ptisim_class";
// Node extras key holding the mesh's instance id.
inline constexpr char kInstanceKey[] = "ptisim_instance";
// Material extras key holding Material::specular.
inline constexpr char kSpecularKey[] = "ptisim_specular";
// Root node extras key (true) marking ExportGlb's ENU-to-y-up root node.
inline constexpr char kEnuRootKey[] = "ptisim_enu_root";

// glTF y-up from ENU z-up: x = east, y = up, z = south (-north).
Eigen::Matrix3d GltfFromEnu();

// Throws slam::InputError for file `path` naming `field` ("": the whole file).
[[noreturn]] void Fail(const std::string& path, const std::string& field,
                       const std::string& what);

}  // namespace ptisim::sim::gltf
