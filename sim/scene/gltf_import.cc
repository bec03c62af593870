#include "sim/scene/gltf_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <utility>

#include <tiny_gltf.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "sim/scene/gltf_checks.h"
#include "sim/scene/gltf_common.h"
#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

using gltf::Fail;
using gltf::GltfFromEnu;
using gltf::kClassKey;
using gltf::kEnuRootKey;
using gltf::kInstanceKey;
using gltf::kSpecularKey;

constexpr int kMaxNodeDepth = 1024;  // deeper hierarchies are treated as malformed

// Class keyword in a node name; "background" goes before its suffix "ground".
std::optional<ObjectClass> ClassFromName(std::string name) {
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* keyword :
       {"insulator", "tower", "conductor", "fitting", "background", "ground"}) {
    ObjectClass c;
    if (name.find(keyword) != std::string::npos && ParseObjectClass(keyword, &c))
      return c;
  }
  return std::nullopt;
}

// The little-endian uint32 at byte `at` of a GLB (0 past its end).
uint64_t GlbU32(const std::vector<unsigned char>& bytes, uint64_t at) {
  uint32_t v = 0;  // GLB is little-endian, like every target we build for
  if (at + 4 <= bytes.size()) std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

bool IsGlb(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// Bytes of a .gltf/.glb file. GLB chunk lengths are checked here because
// tinygltf 2.7 reads up to 8 bytes past a BIN chunk whose length lies.
std::vector<unsigned char> ReadGltfBytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "", "file not found");
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (in.bad()) Fail(path, "", "cannot read file");
  if (bytes.size() >= std::numeric_limits<uint32_t>::max()) {
    Fail(path, "", "file is 4 GiB or larger, which glTF does not allow");
  }
  if (!IsGlb(bytes)) return bytes;
  const auto u32 = [&](uint64_t at) { return GlbU32(bytes, at); };
  const uint64_t size = bytes.size(), length = u32(8), json_end = 20 + u32(12);
  if (size < 20 || u32(4) != 2) Fail(path, "", "not a glTF 2.0 binary; re-export it");
  if (length > size || json_end > length ||
      (json_end < length && json_end + 8 + u32(json_end) > length)) {
    Fail(path, "",
         "truncated GLB: chunk lengths exceed the file size (" + std::to_string(size) +
             " bytes); re-export the file");
  }
  return bytes;
}

// The JSON text of a file ReadGltfBytes returned: all of a .gltf, the JSON
// chunk of a .glb (at byte 20, its length at byte 12).
std::pair<const char*, size_t> JsonText(const std::vector<unsigned char>& bytes) {
  const char* text = reinterpret_cast<const char*>(bytes.data());
  return IsGlb(bytes) ? std::pair(text + 20, static_cast<size_t>(GlbU32(bytes, 12)))
                      : std::pair(text, bytes.size());
}

// Estimated memory of the textures already in the scene, bytes.
uint64_t SceneTextureBytes(const Scene& scene) {
  uint64_t bytes = 0;
  for (const Texture& t : scene.textures) {
    bytes += t.srgb.size();
    for (const Texture::Level& level : t.mips) bytes += level.srgb.size();
  }
  return bytes;
}

class Importer {
 public:
  Importer(const std::string& path, const GltfImportOptions& options, Scene* scene)
      : path_(path), options_(options), scene_(scene) {}

  void Run() {
    Load();
    material_of_.assign(model_.materials.size(), -1);
    texture_of_.assign(model_.images.size(), -1);
    visited_.assign(model_.nodes.size(), false);
    triangles_ = scene_->TriangleCount();
    // New ids go after both the scene's ids and the file's own ptisim ids.
    next_instance_ = scene_->MaxInstanceId() + 1;
    extras_instance_.resize(model_.nodes.size());
    for (size_t i = 0; i < model_.nodes.size(); ++i) {
      const tinygltf::Value& extras = model_.nodes[i].extras;
      if (!extras.Has(kInstanceKey)) continue;
      const tinygltf::Value& v = extras.Get(kInstanceKey);
      const double id = v.IsNumber() ? v.GetNumberAsDouble() : -1.0;
      if (!(id >= 0.0 && id <= kMaxInstanceId && id == std::floor(id))) {
        Fail("nodes[" + std::to_string(i) + "].extras." + kInstanceKey,
             "must be an integer in [0, " + std::to_string(kMaxInstanceId) +
                 "]: instance masks are 16-bit");
      }
      extras_instance_[i] = static_cast<uint32_t>(id);
      next_instance_ = std::max(next_instance_, *extras_instance_[i] + 1);
    }
    Eigen::Matrix4d enu_from_gltf = Eigen::Matrix4d::Identity();
    enu_from_gltf.topLeftCorner<3, 3>() = GltfFromEnu().transpose();
    for (const auto& [root, field] : Roots()) {
      const tinygltf::Value& extras = model_.nodes[root].extras;
      const bool ptisim_root = extras.Has(kEnuRootKey) &&
                               extras.Get(kEnuRootKey).IsBool() &&
                               extras.Get(kEnuRootKey).Get<bool>();
      ImportNode(root, field,
                 (ptisim_root || options_.y_up)
                     ? options_.world_from_model * enu_from_gltf
                     : options_.world_from_model,
                 0);
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    gltf::Fail(path_, field, what);
  }

  // Throws unless 0 <= index < items.size().
  template <typename T>
  void CheckIndex(int index, const std::vector<T>& items,
                  const std::string& field) const {
    if (index < 0 || static_cast<size_t>(index) >= items.size()) {
      Fail(field, "index " + std::to_string(index) + " is out of range (" +
                      std::to_string(items.size()) + " in the file)");
    }
  }

  void Load() {
    const std::vector<unsigned char> bytes = ReadGltfBytes(path_);
    std::string base_dir = std::filesystem::path(path_).parent_path().string();
    if (base_dir.empty()) base_dir = ".";
    const auto [json, json_size] = JsonText(bytes);
    gltf::CheckJsonDepth(json, json_size, path_);
    gltf::CheckUris(json, json_size, base_dir, path_);
    tinygltf::TinyGLTF loader;
    gltf::LoadGuard guard(&loader, base_dir, SceneTextureBytes(*scene_));
    std::string err, warn;
    bool ok = false;
    try {  // tinygltf 2.7 can throw std::out_of_range on empty buffers
      const auto size = static_cast<unsigned int>(bytes.size());
      ok = IsGlb(bytes)
               ? loader.LoadBinaryFromMemory(&model_, &err, &warn, bytes.data(), size,
                                             base_dir)
               : loader.LoadASCIIFromString(&model_, &err, &warn, json, size, base_dir);
    } catch (const std::exception& e) {
      ok = false;
      err = e.what();
    }
    if (!guard.refusal().empty()) Fail(guard.refused_field(), guard.refusal());
    while (!err.empty() && std::isspace(static_cast<unsigned char>(err.back()))) {
      err.pop_back();
    }
    if (!ok) Fail("", "cannot parse glTF: " + (err.empty() ? "unknown error" : err));
  }

  // Root nodes with their field names: the default scene's, else parentless nodes.
  std::vector<std::pair<int, std::string>> Roots() const {
    std::vector<std::pair<int, std::string>> roots;
    if (model_.scenes.empty()) {
      std::vector<bool> is_child(model_.nodes.size(), false);
      for (const tinygltf::Node& node : model_.nodes) {
        for (int c : node.children) {
          if (c >= 0 && static_cast<size_t>(c) < is_child.size()) is_child[c] = true;
        }
      }
      for (size_t i = 0; i < model_.nodes.size(); ++i) {
        if (!is_child[i]) roots.emplace_back(i, "nodes[" + std::to_string(i) + "]");
      }
      return roots;
    }
    const int s = model_.defaultScene;
    const int scene = (s >= 0 && s < static_cast<int>(model_.scenes.size())) ? s : 0;
    const std::vector<int>& nodes = model_.scenes[scene].nodes;
    for (size_t k = 0; k < nodes.size(); ++k) {
      roots.emplace_back(nodes[k], "scenes[" + std::to_string(scene) + "].nodes[" +
                                       std::to_string(k) + "]");
      CheckIndex(nodes[k], model_.nodes, roots.back().second);
    }
    return roots;
  }

  // parent_from_node from `matrix` (column-major) or translation * rotation * scale.
  Eigen::Matrix4d LocalMatrix(const tinygltf::Node& node,
                              const std::string& field) const {
    auto check_size = [&](const std::vector<double>& v, size_t n, const char* name) {
      if (!v.empty() && v.size() != n) {
        Fail(field + "." + name, "needs " + std::to_string(n) + " numbers");
      }
      return !v.empty();
    };
    if (check_size(node.matrix, 16, "matrix")) {
      return Eigen::Map<const Eigen::Matrix4d>(node.matrix.data());
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (check_size(node.translation, 3, "translation")) {
      m.topRightCorner<3, 1>() = Eigen::Vector3d(node.translation.data());
    }
    if (check_size(node.rotation, 4, "rotation")) {
      const std::vector<double>& r = node.rotation;
      const Eigen::Quaterniond q(r[3], r[0], r[1], r[2]);  // glTF order: x, y, z, w
      if (!(q.norm() > 1e-12)) Fail(field + ".rotation", "quaternion is zero");
      m.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
    }
    if (check_size(node.scale, 3, "scale")) {
      m.topLeftCorner<3, 3>() *= Eigen::Vector3d(node.scale.data()).asDiagonal();
    }
    return m;
  }

  void ImportNode(int index, const std::string& field,
                  const Eigen::Matrix4d& world_from_parent, int depth) {
    if (visited_[index] || depth > kMaxNodeDepth) {
      Fail(field, "node " + std::to_string(index) +
                      " is reached twice or nested too deep; nodes must form a tree");
    }
    visited_[index] = true;
    const tinygltf::Node& node = model_.nodes[index];
    const std::string node_field = "nodes[" + std::to_string(index) + "]";
    const Eigen::Matrix4d world_from_node =
        world_from_parent * LocalMatrix(node, node_field);
    if (!world_from_node.allFinite()) Fail(node_field, "transform is not finite");
    if (node.mesh != -1) ImportNodeMesh(index, world_from_node);
    for (size_t k = 0; k < node.children.size(); ++k) {
      const std::string child_field = node_field + ".children[" + std::to_string(k) + "]";
      CheckIndex(node.children[k], model_.nodes, child_field);
      ImportNode(node.children[k], child_field, world_from_node, depth + 1);
    }
  }

  void ImportNodeMesh(int index, const Eigen::Matrix4d& world_from_node) {
    const tinygltf::Node& node = model_.nodes[index];
    const std::string field = "nodes[" + std::to_string(index) + "]";
    CheckIndex(node.mesh, model_.meshes, field + ".mesh");
    const tinygltf::Mesh& gltf_mesh = model_.meshes[node.mesh];
    const std::string name = !node.name.empty()        ? node.name
                             : !gltf_mesh.name.empty() ? gltf_mesh.name
                                                       : "node_" + std::to_string(index);
    // Class and instance: ptisim extras, else the name's keyword, else defaults.
    ObjectClass object_class = options_.default_class;
    if (node.extras.Has(kClassKey)) {
      const tinygltf::Value& v = node.extras.Get(kClassKey);
      if (!v.IsString() || !ParseObjectClass(v.Get<std::string>(), &object_class)) {
        Fail(field + ".extras." + kClassKey,
             "unknown class; use insulator, tower, conductor, fitting, ground or "
             "background");
      }
    } else if (auto c = ClassFromName(name)) {
      object_class = *c;
    }
    if (!extras_instance_[index] && next_instance_ > kMaxInstanceId) {
      Fail(field, "the scene needs more than " + std::to_string(kMaxInstanceId) +
                      " instance ids, which 16-bit instance masks cannot hold; merge "
                      "meshes or import fewer models");
    }
    const uint32_t instance =
        extras_instance_[index] ? *extras_instance_[index] : next_instance_++;
    const bool ptisim_node = node.extras.Has(kClassKey) || node.extras.Has(kInstanceKey);
    for (size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
      Mesh mesh = ImportPrimitive(node.mesh, p, world_from_node, ptisim_node);
      mesh.name = options_.name_prefix + name;
      if (gltf_mesh.primitives.size() > 1) mesh.name += "_" + std::to_string(p);
      mesh.object_class = object_class;
      mesh.instance_id = instance;
      scene_->meshes.push_back(std::move(mesh));
    }
  }

  // Validates accessor `index` and returns its first byte and byte stride.
  std::pair<const unsigned char*, size_t> View(int index, int component_type,
                                               int num_components,
                                               const std::string& field) const {
    CheckIndex(index, model_.accessors, field);
    const tinygltf::Accessor& acc = model_.accessors[index];
    const std::string where = "accessor " + std::to_string(index) + ": ";
    if (acc.componentType != component_type ||
        tinygltf::GetNumComponentsInType(acc.type) != num_components || acc.normalized) {
      Fail(field,
           where + "unsupported type; expected " +
               (num_components == 1 ? std::string("unsigned indices")
                                    : "FLOAT VEC" + std::to_string(num_components)));
    }
    if (acc.sparse.isSparse) Fail(field, where + "sparse accessors are not supported");
    if (acc.count == 0) Fail(field, where + "count is 0");
    // bufferView -1 (all zeros) only makes sense with sparse data.
    CheckIndex(acc.bufferView, model_.bufferViews, field + " (accessor bufferView)");
    const tinygltf::BufferView& bv = model_.bufferViews[acc.bufferView];
    CheckIndex(bv.buffer, model_.buffers, field + " (bufferView buffer)");
    const std::vector<unsigned char>& data = model_.buffers[bv.buffer].data;
    const size_t element =
        static_cast<size_t>(tinygltf::GetComponentSizeInBytes(component_type)) *
        num_components;
    const size_t stride = bv.byteStride == 0 ? element : bv.byteStride;
    // Checked in this order, no term below can overflow: count <= byteLength.
    const bool fits =
        bv.byteOffset <= data.size() && bv.byteLength <= data.size() - bv.byteOffset &&
        stride >= element && stride <= 256 && acc.byteOffset <= bv.byteLength &&
        acc.count <= bv.byteLength &&
        acc.byteOffset + (acc.count - 1) * stride + element <= bv.byteLength;
    if (!fits) Fail(field, where + "data runs past the end of its bufferView or buffer");
    return {data.data() + bv.byteOffset + acc.byteOffset, stride};
  }

  template <int N>
  std::vector<Eigen::Matrix<float, N, 1>> ReadFloats(int index,
                                                     const std::string& field) const {
    const auto [data, stride] = View(index, TINYGLTF_COMPONENT_TYPE_FLOAT, N, field);
    std::vector<Eigen::Matrix<float, N, 1>> out(model_.accessors[index].count);
    for (size_t i = 0; i < out.size(); ++i) {
      std::memcpy(out[i].data(), data + i * stride, sizeof(float) * N);
      if (!out[i].allFinite()) Fail(field, "contains NaN or infinity");
    }
    return out;
  }

  std::vector<uint32_t> ReadIndices(int index, const std::string& field,
                                    size_t num_vertices) const {
    CheckIndex(index, model_.accessors, field);
    const int type = model_.accessors[index].componentType;
    const int bytes = tinygltf::GetComponentSizeInBytes(type);
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      Fail(field, "indices must be unsigned byte, short or int");
    }
    const auto [data, stride] = View(index, type, 1, field);
    std::vector<uint32_t> out(model_.accessors[index].count, 0);
    for (size_t i = 0; i < out.size(); ++i) {
      uint8_t b[4] = {0, 0, 0, 0};  // little-endian, zero-extended
      std::memcpy(b, data + i * stride, bytes);
      out[i] = b[0] | b[1] << 8 | b[2] << 16 | static_cast<uint32_t>(b[3]) << 24;
      if (out[i] >= num_vertices) {
        Fail(field, "index " + std::to_string(out[i]) + " at position " +
                        std::to_string(i) + " is out of range (" +
                        std::to_string(num_vertices) + " vertices); fix the index data");
      }
    }
    return out;
  }

  Mesh ImportPrimitive(int mesh_index, size_t prim_index,
                       const Eigen::Matrix4d& world_from_node,
                       bool keep_missing_normals) {
    const tinygltf::Primitive& prim = model_.meshes[mesh_index].primitives[prim_index];
    const std::string mesh_field = "meshes[" + std::to_string(mesh_index) + "]";
    const std::string field =
        mesh_field + ".primitives[" + std::to_string(prim_index) + "]";
    if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
      Fail(field + ".mode", "mode " + std::to_string(prim.mode) + " in " + mesh_field +
                                " is not TRIANGLES (4); triangulate the mesh");
    }
    auto attribute = [&](const std::string& name) {
      auto it = prim.attributes.find(name);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    Mesh mesh;
    int tex_coord = 0;
    mesh.material = MaterialIndex(prim.material, field + ".material", &tex_coord);
    if (attribute("POSITION") == -1) Fail(field + ".attributes.POSITION", "is missing");
    mesh.positions = ReadFloats<3>(attribute("POSITION"), field + ".attributes.POSITION");
    const size_t n = mesh.positions.size();  // < 2^32 / 12: indices fit an int
    if (attribute("NORMAL") != -1) {
      mesh.normals = ReadFloats<3>(attribute("NORMAL"), field + ".attributes.NORMAL");
    }
    const std::string uv_name = "TEXCOORD_" + std::to_string(tex_coord);
    if (attribute(uv_name) != -1) {
      mesh.uvs = ReadFloats<2>(attribute(uv_name), field + ".attributes." + uv_name);
    }
    if ((!mesh.normals.empty() && mesh.normals.size() != n) ||
        (!mesh.uvs.empty() && mesh.uvs.size() != n)) {
      Fail(field + ".attributes", "attribute counts differ from the POSITION count");
    }
    std::vector<uint32_t> indices(n);
    for (size_t i = 0; i < n; ++i) indices[i] = static_cast<uint32_t>(i);
    if (prim.indices != -1) indices = ReadIndices(prim.indices, field + ".indices", n);
    if (indices.size() % 3 != 0) {
      Fail(field + ".indices", "triangle list length is not a multiple of 3");
    }
    // Checked before the triangles (and MakeFlat's copies) are made; what is
    // read so far is no larger than the file's buffers.
    triangles_ += indices.size() / 3;
    if (triangles_ > kMaxSceneTriangles) {
      Fail(field, "the scene would have " + std::to_string(triangles_) +
                      " triangles; at most " + std::to_string(kMaxSceneTriangles) +
                      " are allowed (simplify the model)");
    }
    // A mirroring transform turns counter-clockwise faces clockwise (glTF 2.0,
    // "Meshes"); swapping two corners keeps them counter-clockwise outside.
    const Eigen::Matrix3d a = world_from_node.topLeftCorner<3, 3>();
    const bool mirrored = a.determinant() < 0;
    for (size_t i = 0; i + 2 < indices.size(); i += 3) {
      mesh.triangles.emplace_back(indices[i], indices[mirrored ? i + 2 : i + 1],
                                  indices[mirrored ? i + 1 : i + 2]);
    }
    const Eigen::Vector3d t = world_from_node.topRightCorner<3, 1>();
    for (Eigen::Vector3f& p : mesh.positions) {
      p = (a * p.cast<double>() + t).cast<float>();
    }
    // Normals go by the inverse transpose; a singular one yields NaN -> up.
    const Eigen::Matrix3d normal_from_model = a.inverse().transpose();
    for (Eigen::Vector3f& v : mesh.normals) {
      const Eigen::Vector3d w = normal_from_model * v.cast<double>();
      v = w.norm() > 1e-12 ? Eigen::Vector3f(w.normalized().cast<float>())
                           : Eigen::Vector3f::UnitZ();
    }
    if (mesh.normals.empty() && !keep_missing_normals) MakeFlat(&mesh);
    return mesh;
  }

  // Unshares vertices and gives each triangle its face normal: without
  // NORMAL, glTF 2.0 requires flat normals.
  static void MakeFlat(Mesh* mesh) {
    Mesh flat;
    for (const Eigen::Vector3i& tri : mesh->triangles) {
      const Eigen::Vector3f& p0 = mesh->positions[tri[0]];
      Eigen::Vector3f normal =
          (mesh->positions[tri[1]] - p0).cross(mesh->positions[tri[2]] - p0);
      normal = normal.norm() > 0 ? normal.normalized()
                                 : Eigen::Vector3f(Eigen::Vector3f::UnitZ());
      const int base = static_cast<int>(flat.positions.size());
      for (int k = 0; k < 3; ++k) {
        flat.positions.push_back(mesh->positions[tri[k]]);
        flat.normals.push_back(normal);
        if (!mesh->uvs.empty()) flat.uvs.push_back(mesh->uvs[tri[k]]);
      }
      flat.triangles.emplace_back(base, base + 1, base + 2);
    }
    mesh->positions = std::move(flat.positions);
    mesh->normals = std::move(flat.normals);
    mesh->uvs = std::move(flat.uvs);
    mesh->triangles = std::move(flat.triangles);
  }

  // Scene material for glTF material `index` (-1: glTF's default material);
  // sets the TEXCOORD set its base colour texture reads.
  int MaterialIndex(int index, const std::string& field, int* tex_coord) {
    if (index == -1) {
      if (default_material_ < 0) {
        Material m;  // glTF 2.0 default material: white, metallic 1, roughness 1
        m.name = options_.name_prefix + "gltf_default";
        m.base_color = Eigen::Vector3f::Ones();
        m.metallic = m.roughness = 1.0f;
        default_material_ = scene_->AddMaterial(m);
      }
      return default_material_;
    }
    CheckIndex(index, model_.materials, field);
    const tinygltf::PbrMetallicRoughness& pbr =
        model_.materials[index].pbrMetallicRoughness;
    *tex_coord = pbr.baseColorTexture.texCoord;
    if (material_of_[index] >= 0) return material_of_[index];
    const std::string mfield = "materials[" + std::to_string(index) + "]";
    Material m;
    m.name = model_.materials[index].name;
    if (pbr.baseColorFactor.size() != 4) {
      Fail(mfield + ".pbrMetallicRoughness.baseColorFactor", "needs 4 numbers");
    }
    for (int c = 0; c < 3; ++c) {
      m.base_color[c] =
          std::clamp(static_cast<float>(pbr.baseColorFactor[c]), 0.0f, 1.0f);
    }
    m.metallic = std::clamp(static_cast<float>(pbr.metallicFactor), 0.0f, 1.0f);
    m.roughness = std::clamp(static_cast<float>(pbr.roughnessFactor), 0.0f, 1.0f);
    const tinygltf::Value& extras = model_.materials[index].extras;
    if (extras.Has(kSpecularKey) && extras.Get(kSpecularKey).IsNumber()) {
      const double s = extras.Get(kSpecularKey).GetNumberAsDouble();
      if (std::isfinite(s) && s >= 0.0) m.specular = static_cast<float>(s);
    }
    const int t = pbr.baseColorTexture.index;
    if (t != -1) {
      CheckIndex(t, model_.textures,
                 mfield + ".pbrMetallicRoughness.baseColorTexture.index");
      const int source = model_.textures[t].source;
      // A texture without source uses an image extension (KTX2, WebP) we skip.
      if (source != -1) {
        CheckIndex(source, model_.images, "textures[" + std::to_string(t) + "].source");
        m.base_color_texture = TextureIndex(source);
      }
    }
    material_of_[index] = scene_->AddMaterial(m);
    return material_of_[index];
  }

  // Scene texture for glTF image `index`: 8-bit sRGB RGB, alpha dropped.
  int TextureIndex(int index) {
    if (texture_of_[index] >= 0) return texture_of_[index];
    const tinygltf::Image& image = model_.images[index];
    const std::string field = "images[" + std::to_string(index) + "]";
    if (image.image.empty()) {
      Fail(field, "image '" + image.uri + "' could not be loaded; embed a PNG or JPEG");
    }
    const int c = image.component, bytes = image.bits / 8;
    if (image.width <= 0 || image.height <= 0 || c < 1 || c > 4 ||
        (bytes != 1 && bytes != 2) ||
        image.image.size() !=
            static_cast<size_t>(image.width) * image.height * c * bytes) {
      Fail(field, "unsupported pixel layout; use an 8- or 16-bit PNG or JPEG");
    }
    Texture tex;
    tex.name = image.name.empty() ? field : image.name;
    tex.width = image.width;
    tex.height = image.height;
    const size_t pixels = static_cast<size_t>(tex.width) * tex.height;
    tex.srgb.resize(pixels * 3);
    for (size_t i = 0; i < pixels; ++i) {
      for (int k = 0; k < 3; ++k) {
        // Grey images repeat channel 0; 16-bit samples keep their high byte.
        const size_t at = (i * c + (c < 3 ? 0 : k)) * bytes + (bytes - 1);
        tex.srgb[i * 3 + k] = image.image[at];
      }
    }
    tex.BuildMips();
    scene_->textures.push_back(std::move(tex));
    texture_of_[index] = static_cast<int>(scene_->textures.size()) - 1;
    return texture_of_[index];
  }

  const std::string& path_;
  const GltfImportOptions& options_;
  Scene* scene_;
  tinygltf::Model model_;
  std::vector<int> material_of_;  // glTF material -> scene material, -1: not yet
  std::vector<int> texture_of_;   // glTF image -> scene texture, -1: not yet
  std::vector<bool> visited_;     // per glTF node, to reject cycles
  std::vector<std::optional<uint32_t>> extras_instance_;  // per glTF node
  int default_material_ = -1;  // scene index of glTF's default material
  uint32_t next_instance_ = 1;
  size_t triangles_ = 0;  // in the scene, counting the primitives imported so far
};

}  // namespace

void ImportGltf(const std::string& path, const GltfImportOptions& options, Scene* scene) {
  PTISIM_CHECK(scene != nullptr);
  // On error, leave the scene as it was.
  const size_t meshes = scene->meshes.size(), materials = scene->materials.size(),
               textures = scene->textures.size();
  try {
    Importer(path, options, scene).Run();
  } catch (...) {
    scene->meshes.resize(meshes);
    scene->materials.resize(materials);
    scene->textures.resize(textures);
    throw;
  }
}

}  // namespace ptisim::sim
