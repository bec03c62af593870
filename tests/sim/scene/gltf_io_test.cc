#include "sim/scene/gltf_io.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

namespace fs = std::filesystem;
using slam::InputError;

// A fresh directory under the system temp dir, removed with its content.
struct TempDir {
  TempDir() {
    std::random_device rd;
    path =
        fs::temp_directory_path() /
        ("ptisim_gltf_io_test_" + std::to_string(getpid()) + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string File(const std::string& name) const { return (path / name).string(); }
  fs::path path;
};

std::vector<unsigned char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// A textured insulator quad, a metallic tower cube without normals and a
// conductor cube with normals, each its own instance.
Scene MakeTestScene() {
  Scene scene;
  scene.name = "gltf_test";
  Texture tex;
  tex.name = "checker";
  tex.width = 5;
  tex.height = 3;
  for (int y = 0; y < tex.height; ++y) {
    for (int x = 0; x < tex.width; ++x) {
      tex.srgb.insert(tex.srgb.end(),
                      {static_cast<uint8_t>(50 * x), static_cast<uint8_t>(90 * y),
                       static_cast<uint8_t>((x + y) % 2 ? 255 : 7)});
    }
  }
  tex.BuildMips();
  scene.textures.push_back(tex);
  Material glaze;
  glaze.name = "glaze";
  glaze.base_color = {0.8f, 0.7f, 0.6f};
  glaze.base_color_texture = 0;
  glaze.roughness = 0.2f;
  glaze.specular = 0.65f;
  Material steel;
  steel.name = "steel";
  steel.base_color = {0.55f, 0.56f, 0.58f};
  steel.metallic = 1.0f;
  steel.roughness = 0.45f;
  const int glaze_index = scene.AddMaterial(glaze);
  const int steel_index = scene.AddMaterial(steel);

  Mesh quad;
  quad.name = "insulator_left";
  quad.instance_id = 7;
  quad.object_class = ObjectClass::kInsulator;
  quad.material = glaze_index;
  quad.positions = {{1, 2, 3}, {2, 2, 3}, {2, 3, 3.5f}, {1, 3, 3.5f}};
  quad.normals.assign(4, Eigen::Vector3f(0, -0.4472136f, 0.8944272f));
  quad.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  scene.meshes.push_back(quad);

  Mesh cube;
  cube.name = "tower_leg";
  cube.instance_id = 3;
  cube.object_class = ObjectClass::kTower;
  cube.material = steel_index;
  for (int i = 0; i < 8; ++i) {
    cube.positions.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f,
                                i & 4 ? 10.f : 0.f);
  }
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  scene.meshes.push_back(cube);

  Mesh wire = cube;
  wire.name = "conductor_a";
  wire.instance_id = 12;
  wire.object_class = ObjectClass::kConductor;
  for (Eigen::Vector3f& p : wire.positions) p += Eigen::Vector3f(-30.0f, 4.25f, 20.0f);
  for (const Eigen::Vector3f& p : cube.positions) wire.normals.push_back(p.normalized());
  scene.meshes.push_back(wire);
  return scene;
}

void ExpectSameMesh(const Scene& a_scene, const Mesh& a, const Scene& b_scene,
                    const Mesh& b) {
  SCOPED_TRACE(a.name);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.instance_id, b.instance_id);
  EXPECT_EQ(a.object_class, b.object_class);
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (size_t i = 0; i < a.triangles.size(); ++i)
    EXPECT_EQ(a.triangles[i], b.triangles[i]);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i) {
    EXPECT_LT((a.positions[i] - b.positions[i]).norm(), 1e-5f) << "vertex " << i;
  }
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (size_t i = 0; i < a.normals.size(); ++i) {
    EXPECT_LT((a.normals[i] - b.normals[i]).norm(), 1e-5f) << "normal " << i;
  }
  ASSERT_EQ(a.uvs.size(), b.uvs.size());
  for (size_t i = 0; i < a.uvs.size(); ++i) EXPECT_EQ(a.uvs[i], b.uvs[i]);

  const Material& ma = a_scene.materials[a.material];
  const Material& mb = b_scene.materials[b.material];
  EXPECT_EQ(ma.name, mb.name);
  EXPECT_EQ(ma.base_color, mb.base_color);
  EXPECT_EQ(ma.metallic, mb.metallic);
  EXPECT_EQ(ma.roughness, mb.roughness);
  EXPECT_EQ(ma.specular, mb.specular);
  ASSERT_EQ(ma.base_color_texture < 0, mb.base_color_texture < 0);
  if (ma.base_color_texture >= 0) {
    const Texture& ta = a_scene.textures[ma.base_color_texture];
    const Texture& tb = b_scene.textures[mb.base_color_texture];
    EXPECT_EQ(ta.width, tb.width);
    EXPECT_EQ(ta.height, tb.height);
    EXPECT_EQ(ta.srgb, tb.srgb);
    EXPECT_EQ(ta.mips.size(), tb.mips.size());
  }
}

TEST(GltfIo, ExportThenImportIsIdentity) {
  TempDir dir;
  const Scene scene = MakeTestScene();
  const std::string path = dir.File("scene.glb");
  ExportGlb(scene, path);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  Scene back;
  ImportGltf(path, GltfImportOptions(), &back);
  ASSERT_EQ(back.meshes.size(), scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    ExpectSameMesh(scene, scene.meshes[i], back, back.meshes[i]);
  }
  EXPECT_EQ(back.materials.size(), 2u);
  EXPECT_EQ(back.textures.size(), 1u);
  EXPECT_EQ(back.TriangleCount(), scene.TriangleCount());

  // The ptisim root marker is undone whatever y_up says.
  Scene z_up;
  GltfImportOptions options;
  options.y_up = false;
  ImportGltf(path, options, &z_up);
  ASSERT_EQ(z_up.meshes.size(), scene.meshes.size());
  ExpectSameMesh(scene, scene.meshes[2], z_up, z_up.meshes[2]);
}

TEST(GltfIo, ImportAppendsToAnExistingScene) {
  TempDir dir;
  const Scene scene = MakeTestScene();
  const std::string path = dir.File("scene.glb");
  ExportGlb(scene, path);

  Scene target = MakeTestScene();
  GltfImportOptions options;
  options.name_prefix = "copy/";
  ImportGltf(path, options, &target);
  ASSERT_EQ(target.meshes.size(), 6u);
  EXPECT_EQ(target.materials.size(), 4u);
  EXPECT_EQ(target.textures.size(), 2u);
  const Mesh& quad = target.meshes[3];
  EXPECT_EQ(quad.name, "copy/insulator_left");
  EXPECT_EQ(quad.material, 2);
  EXPECT_EQ(target.materials[quad.material].base_color_texture, 1);
  EXPECT_EQ(quad.instance_id, 7u);  // ptisim extras ids are kept
}

// The JSON chunk of a .glb file.
nlohmann::json GlbJson(const std::string& path) {
  const std::vector<unsigned char> bytes = ReadBytes(path);
  EXPECT_GE(bytes.size(), 20u);
  EXPECT_EQ(std::memcmp(bytes.data(), "glTF", 4), 0);
  uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_length);
}

TEST(GltfIo, ExportWritesYUpRootExtrasBoundsAndPng) {
  TempDir dir;
  const Scene scene = MakeTestScene();
  const std::string path = dir.File("scene.glb");
  ExportGlb(scene, path);
  const nlohmann::json j = GlbJson(path);

  const nlohmann::json& root = j["nodes"][0];
  EXPECT_TRUE(root["extras"]["ptisim_enu_root"].get<bool>());
  ASSERT_EQ(root["rotation"].size(), 4u);
  EXPECT_NEAR(root["rotation"][0].get<double>(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(root["rotation"][3].get<double>(), std::sqrt(0.5), 1e-12);
  ASSERT_EQ(root["children"].size(), 3u);

  const nlohmann::json& quad = j["nodes"][root["children"][0].get<int>()];
  EXPECT_EQ(quad["name"], "insulator_left");
  EXPECT_EQ(quad["extras"]["ptisim_class"], "insulator");
  EXPECT_EQ(quad["extras"]["ptisim_instance"], 7);
  const nlohmann::json& prim = j["meshes"][quad["mesh"].get<int>()]["primitives"][0];
  const nlohmann::json& pos = j["accessors"][prim["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(pos["min"], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_EQ(pos["max"], nlohmann::json({2.0, 3.0, 3.5}));
  EXPECT_TRUE(prim["attributes"].contains("NORMAL"));
  EXPECT_TRUE(prim["attributes"].contains("TEXCOORD_0"));
  EXPECT_EQ(j["accessors"][prim["indices"].get<int>()]["componentType"], 5125);

  const nlohmann::json& glaze = j["materials"][prim["material"].get<int>()];
  EXPECT_NEAR(glaze["extras"]["ptisim_specular"].get<double>(), 0.65, 1e-6);
  EXPECT_EQ(glaze["pbrMetallicRoughness"]["baseColorFactor"][3], 1.0);
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0]["mimeType"], "image/png");
  EXPECT_TRUE(j["images"][0].contains("bufferView"));
}

// A plain y-up .gltf plus .bin: one triangle (positions interleaved with a
// padding float, byte stride 16; u8 indices) used by four nodes.
std::string WritePlainGltf(const TempDir& dir, const std::string& name,
                           const std::vector<uint8_t>& indices, int mode = 4) {
  const float vertices[12] = {0, 1, 0, 99, 1, 1, 0, 99, 0, 1, -1, 99};
  std::vector<unsigned char> bin(52, 0);
  std::memcpy(bin.data(), vertices, sizeof(vertices));
  std::memcpy(bin.data() + 48, indices.data(), indices.size());
  WriteBytes(dir.File(name + ".bin"), bin.data(), bin.size());
  const std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 3]}],
  "nodes": [
    {"name": "insulator_3", "mesh": 0},
    {"name": "Parent", "translation": [0, 2, 0], "children": [2]},
    {"name": "thing", "mesh": 1},
    {"name": "Background_Trees", "mesh": 0}
  ],
  "meshes": [
    {"name": "m0", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1,
                                   "mode": )" +
                           std::to_string(mode) +
                           R"(}]},
    {"name": "m1", "primitives": [{"attributes": {"POSITION": 0}}]}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
     "min": [0, 1, -1], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"}
  ],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 48, "byteStride": 16},
    {"buffer": 0, "byteOffset": 48, "byteLength": 3}
  ],
  "buffers": [{"uri": ")" + name +
                           R"(.bin", "byteLength": 52}]
})";
  const std::string path = dir.File(name + ".gltf");
  WriteBytes(path, json.data(), json.size());
  return path;
}

TEST(GltfIo, PlainYUpGltfGetsClassesFromNamesAndEnuAxes) {
  TempDir dir;
  const std::string path = WritePlainGltf(dir, "plain", {0, 1, 2});
  Scene scene;
  scene.meshes.emplace_back();
  scene.meshes.back().instance_id = 5;
  GltfImportOptions options;
  options.default_class = ObjectClass::kGround;
  ImportGltf(path, options, &scene);
  ASSERT_EQ(scene.meshes.size(), 4u);

  const Mesh& insulator = scene.meshes[1];
  EXPECT_EQ(insulator.name, "insulator_3");
  EXPECT_EQ(insulator.object_class, ObjectClass::kInsulator);
  EXPECT_EQ(insulator.instance_id, 6u);
  ASSERT_EQ(insulator.triangles.size(), 1u);
  // glTF (0, 1, 0) is 1 m up: ENU (0, 0, 1); glTF -z is north.
  ASSERT_EQ(insulator.positions.size(), 3u);
  EXPECT_LT((insulator.positions[0] - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6f);
  EXPECT_LT((insulator.positions[2] - Eigen::Vector3f(0, 1, 1)).norm(), 1e-6f);
  // No NORMAL: flat normals, here facing up.
  ASSERT_EQ(insulator.normals.size(), 3u);
  EXPECT_LT((insulator.normals[0] - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6f);

  const Mesh& thing = scene.meshes[2];  // child of "Parent", 2 m higher, no indices
  EXPECT_EQ(thing.object_class, ObjectClass::kGround);
  EXPECT_EQ(thing.instance_id, 7u);
  ASSERT_EQ(thing.triangles.size(), 1u);
  EXPECT_LT((thing.positions[0] - Eigen::Vector3f(0, 0, 3)).norm(), 1e-6f);

  const Mesh& trees = scene.meshes[3];  // same glTF mesh, another node
  EXPECT_EQ(trees.object_class, ObjectClass::kBackground);
  EXPECT_EQ(trees.instance_id, 8u);
  EXPECT_EQ(insulator.material, thing.material);  // glTF default material, once
  EXPECT_EQ(scene.materials.size(), 1u);
}

TEST(GltfIo, WorldFromModelPlacesThePlainModel) {
  TempDir dir;
  const std::string path = WritePlainGltf(dir, "plain", {0, 1, 2});
  Scene scene;
  GltfImportOptions options;
  options.world_from_model.topRightCorner<3, 1>() = Eigen::Vector3d(10, 20, 0);
  options.name_prefix = "site/";
  ImportGltf(path, options, &scene);
  ASSERT_EQ(scene.meshes.size(), 3u);
  EXPECT_EQ(scene.meshes[0].name, "site/insulator_3");
  EXPECT_LT((scene.meshes[0].positions[0] - Eigen::Vector3f(10, 20, 1)).norm(), 1e-5f);
}

// Expects ImportGltf(path) to throw an InputError naming the file (and
// `field` when given); the scene must stay untouched.
void ExpectImportError(const std::string& path, const std::string& field = "") {
  Scene scene = MakeTestScene();
  const size_t meshes = scene.meshes.size();
  try {
    ImportGltf(path, GltfImportOptions(), &scene);
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.where().file, path);
    if (!field.empty()) {
      EXPECT_EQ(e.where().field, field) << e.what();
    }
  }
  EXPECT_EQ(scene.meshes.size(), meshes);
}

TEST(GltfIo, TruncatedGlbThrowsNamingTheFile) {
  TempDir dir;
  const std::string good = dir.File("scene.glb");
  ExportGlb(MakeTestScene(), good);
  const std::vector<unsigned char> bytes = ReadBytes(good);
  for (size_t keep : {size_t{10}, size_t{24}, bytes.size() / 2, bytes.size() - 4}) {
    SCOPED_TRACE(keep);
    const std::string cut = dir.File("cut_" + std::to_string(keep) + ".glb");
    WriteBytes(cut, bytes.data(), keep);
    ExpectImportError(cut);
  }
}

TEST(GltfIo, GarbageJsonThrowsNamingTheFile) {
  TempDir dir;
  const std::string path = dir.File("bad.gltf");
  const std::string text = "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [";
  WriteBytes(path, text.data(), text.size());
  ExpectImportError(path);
}

TEST(GltfIo, OutOfRangeIndexThrowsNamingFileAndField) {
  TempDir dir;
  ExpectImportError(WritePlainGltf(dir, "bad_index", {0, 1, 7}),
                    "meshes[0].primitives[0].indices");
}

TEST(GltfIo, NonTriangleModeThrowsNamingTheMesh) {
  TempDir dir;
  const std::string path = WritePlainGltf(dir, "lines", {0, 1, 2}, /*mode=*/1);
  ExpectImportError(path, "meshes[0].primitives[0].mode");
}

TEST(GltfIo, MissingFileThrowsNamingTheFile) {
  TempDir dir;
  ExpectImportError(dir.File("does_not_exist.glb"));
}

TEST(GltfIo, UnwritablePathThrowsNamingTheFile) {
  TempDir dir;
  const std::string path = dir.File("no_such_dir/scene.glb");
  try {
    ExportGlb(MakeTestScene(), path);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ptisim::sim
