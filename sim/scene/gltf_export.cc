#include "sim/scene/gltf_io.h"

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include <tiny_gltf.h>
#include <Eigen/Geometry>

#include "sim/scene/gltf_common.h"
#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

// Appends `bytes` to buffer 0 (4-byte aligned) and returns the new view.
int AddBufferView(tinygltf::Model* model, const void* data, size_t bytes, int target) {
  std::vector<unsigned char>& buf = model->buffers[0].data;
  buf.resize((buf.size() + 3) & ~size_t{3}, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buf.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  model->bufferViews.push_back(view);
  return static_cast<int>(model->bufferViews.size()) - 1;
}

// Adds a tightly packed accessor over a fresh view holding `values`.
template <typename T>
int AddAccessor(tinygltf::Model* model, const std::vector<T>& values, int component_type,
                int type, int target) {
  tinygltf::Accessor acc;
  acc.bufferView = AddBufferView(model, values.data(), values.size() * sizeof(T), target);
  acc.componentType = component_type;
  acc.type = type;
  acc.count = values.size();
  model->accessors.push_back(acc);
  return static_cast<int>(model->accessors.size()) - 1;
}

// Embeds `texture` as a PNG image (sRGB bytes as they are) and returns the
// glTF texture index.
int ExportTexture(const Texture& texture, tinygltf::Model* model) {
  PTISIM_CHECK(texture.width > 0 && texture.height > 0 &&
               texture.srgb.size() ==
                   static_cast<size_t>(texture.width) * texture.height * 3)
      << "texture '" << texture.name << "' has inconsistent size";
  tinygltf::Image pixels;
  pixels.width = texture.width;
  pixels.height = texture.height;
  pixels.component = 3;
  pixels.bits = 8;
  pixels.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  pixels.image = texture.srgb;
  // tinygltf's stb-based writer yields a PNG data URI; store its bytes in the
  // binary chunk instead, as Blender's own exporter does.
  const std::string base_dir, file_name = "texture.png";
  std::string uri, mime;
  std::vector<unsigned char> png;
  const bool ok =
      tinygltf::WriteImageData(&base_dir, &file_name, &pixels, true, &uri, nullptr) &&
      tinygltf::DecodeDataURI(&png, mime, uri, 0, false) && !png.empty();
  PTISIM_CHECK(ok) << "PNG encoding failed for texture '" << texture.name << "'";

  tinygltf::Image image;
  image.name = texture.name;
  image.mimeType = "image/png";
  image.bufferView = AddBufferView(model, png.data(), png.size(), 0);
  model->images.push_back(image);
  tinygltf::Texture gltf_texture;
  gltf_texture.name = texture.name;
  gltf_texture.sampler = 0;
  gltf_texture.source = static_cast<int>(model->images.size()) - 1;
  model->textures.push_back(gltf_texture);
  return static_cast<int>(model->textures.size()) - 1;
}

void ExportMaterials(const Scene& scene, tinygltf::Model* model) {
  tinygltf::Sampler sampler;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  model->samplers.push_back(sampler);
  std::vector<int> texture_of(scene.textures.size(), -1);  // scene -> glTF
  for (const Material& m : scene.materials) {
    tinygltf::Material out;
    out.name = m.name;
    auto& pbr = out.pbrMetallicRoughness;
    pbr.baseColorFactor = {m.base_color.x(), m.base_color.y(), m.base_color.z(), 1.0};
    pbr.metallicFactor = m.metallic;
    pbr.roughnessFactor = m.roughness;
    if (m.base_color_texture >= 0) {
      PTISIM_CHECK(m.base_color_texture < static_cast<int>(scene.textures.size()))
          << "material '" << m.name << "' references a missing texture";
      int& t = texture_of[m.base_color_texture];
      if (t < 0) t = ExportTexture(scene.textures[m.base_color_texture], model);
      pbr.baseColorTexture.index = t;
    }
    tinygltf::Value::Object extras;
    extras[gltf::kSpecularKey] = tinygltf::Value(static_cast<double>(m.specular));
    out.extras = tinygltf::Value(std::move(extras));
    model->materials.push_back(std::move(out));
  }
}

// Adds one glTF mesh and its node for `mesh`; returns the node index.
int ExportMesh(const Mesh& mesh, int num_materials, tinygltf::Model* model) {
  static_assert(sizeof(Eigen::Vector3f) == 12 && sizeof(Eigen::Vector2f) == 8);
  const size_t n = mesh.positions.size();
  PTISIM_CHECK(mesh.normals.empty() || mesh.normals.size() == n) << mesh.name;
  PTISIM_CHECK(mesh.uvs.empty() || mesh.uvs.size() == n) << mesh.name;
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.material =
      (mesh.material >= 0 && mesh.material < num_materials) ? mesh.material : -1;
  const int pos = AddAccessor(model, mesh.positions, TINYGLTF_COMPONENT_TYPE_FLOAT,
                              TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
  Eigen::Vector3f lo = mesh.positions[0], hi = mesh.positions[0];
  for (const Eigen::Vector3f& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  model->accessors[pos].minValues = {lo.x(), lo.y(), lo.z()};
  model->accessors[pos].maxValues = {hi.x(), hi.y(), hi.z()};
  prim.attributes["POSITION"] = pos;
  if (!mesh.normals.empty()) {
    prim.attributes["NORMAL"] =
        AddAccessor(model, mesh.normals, TINYGLTF_COMPONENT_TYPE_FLOAT,
                    TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (!mesh.uvs.empty()) {
    prim.attributes["TEXCOORD_0"] =
        AddAccessor(model, mesh.uvs, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2,
                    TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  std::vector<uint32_t> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      PTISIM_CHECK(tri[k] >= 0 && static_cast<size_t>(tri[k]) < n) << mesh.name;
      indices.push_back(static_cast<uint32_t>(tri[k]));
    }
  }
  prim.indices = AddAccessor(model, indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                             TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);

  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = mesh.name;
  gltf_mesh.primitives.push_back(std::move(prim));
  model->meshes.push_back(std::move(gltf_mesh));
  tinygltf::Node node;
  node.name = mesh.name;
  node.mesh = static_cast<int>(model->meshes.size()) - 1;
  tinygltf::Value::Object extras;
  extras[gltf::kClassKey] =
      tinygltf::Value(std::string(ObjectClassName(mesh.object_class)));
  // tinygltf integers are 32-bit signed; larger ids go out as exact doubles.
  extras[gltf::kInstanceKey] =
      mesh.instance_id <= static_cast<uint32_t>(std::numeric_limits<int>::max())
          ? tinygltf::Value(static_cast<int>(mesh.instance_id))
          : tinygltf::Value(static_cast<double>(mesh.instance_id));
  node.extras = tinygltf::Value(std::move(extras));
  model->nodes.push_back(std::move(node));
  return static_cast<int>(model->nodes.size()) - 1;
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      gltf::Fail(
          path, "",
          "cannot write '" + tmp + "'; check that the directory exists and is writable");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    gltf::Fail(path, "", "cannot rename '" + tmp + "' to the output path");
  }
}

}  // namespace

void ExportGlb(const Scene& scene, const std::string& path) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "PTI-Sim";
  model.buffers.resize(1);
  ExportMaterials(scene, &model);

  tinygltf::Node root;
  root.name = scene.name.empty() ? "ptisim_scene" : scene.name;
  const Eigen::Quaterniond q(gltf::GltfFromEnu());
  root.rotation = {q.x(), q.y(), q.z(), q.w()};
  tinygltf::Value::Object marker;
  marker[gltf::kEnuRootKey] = tinygltf::Value(true);
  root.extras = tinygltf::Value(std::move(marker));
  model.nodes.push_back(root);
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.triangles.empty() || mesh.positions.empty()) continue;
    const int node = ExportMesh(mesh, static_cast<int>(scene.materials.size()), &model);
    model.nodes[0].children.push_back(node);
  }
  if (model.buffers[0].data.empty()) model.buffers.clear();
  if (model.images.empty()) model.samplers.clear();

  tinygltf::Scene gltf_scene;
  gltf_scene.name = root.name;
  gltf_scene.nodes = {0};
  model.scenes.push_back(gltf_scene);
  model.defaultScene = 0;

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  PTISIM_CHECK(writer.WriteGltfSceneToStream(&model, stream, false, true));
  WriteFileAtomically(path, stream.str());
}

}  // namespace ptisim::sim
