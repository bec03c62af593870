#include "sim/scene/scene_assembler.h"

#include "sim/scene/textures.h"
#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

struct CatalogueEntry {
  const char* name;
  Material material;    // base_color_texture filled in from `texture`
  const char* texture;  // texture kind, "" for none
  float tile_m;         // metres per texture repeat
};

Material Make(Eigen::Vector3f color, float metallic, float roughness,
              float specular = 0.5f) {
  Material m;
  m.base_color = color;
  m.metallic = metallic;
  m.roughness = roughness;
  m.specular = specular;
  return m;
}

// Linear-RGB base colours; textures multiply them.
const CatalogueEntry kCatalogue[] = {
    {"steel", Make({0.42f, 0.43f, 0.45f}, 1.0f, 0.55f), "galvanised_steel", 0.6f},
    {"fitting_steel", Make({0.55f, 0.55f, 0.57f}, 1.0f, 0.30f), "", 1.0f},
    {"aluminium", Make({0.75f, 0.75f, 0.77f}, 1.0f, 0.50f), "", 1.0f},
    // Glazed porcelain: smooth dielectric, the brown glaze of 35 kV discs.
    {"ceramic", Make({0.20f, 0.075f, 0.035f}, 0.0f, 0.08f, 0.5f), "glaze", 0.35f},
    // Toughened glass discs: dark green, very smooth, a little more reflective.
    {"glass", Make({0.05f, 0.16f, 0.12f}, 0.0f, 0.03f, 0.6f), "", 1.0f},
    {"gravel", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.90f, 0.4f), "gravel", 1.6f},
    {"membrane", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.75f, 0.4f), "roof_membrane", 5.0f},
    {"concrete", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.85f, 0.4f), "concrete", 2.0f},
    {"brick", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.85f, 0.4f), "brick", 2.0f},
    {"grass", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.95f, 0.3f), "grass", 3.0f},
    {"asphalt", Make({0.35f, 0.35f, 0.36f}, 0.0f, 0.90f, 0.4f), "concrete", 6.0f},
    {"paint_white", Make({0.70f, 0.70f, 0.68f}, 0.0f, 0.50f, 0.5f), "concrete", 1.5f},
    {"paint_grey", Make({0.35f, 0.37f, 0.38f}, 0.3f, 0.45f, 0.5f), "concrete", 1.5f},
    {"facade0", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.60f, 0.5f), "facade", 18.0f},
    {"facade1", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.60f, 0.5f), "facade", 14.0f},
    {"facade2", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.60f, 0.5f), "facade", 22.0f},
    {"facade3", Make({1.0f, 1.0f, 1.0f}, 0.0f, 0.60f, 0.5f), "facade", 16.0f},
};

const CatalogueEntry& Lookup(const std::string& name) {
  for (const CatalogueEntry& e : kCatalogue) {
    if (name == e.name) return e;
  }
  PTISIM_CHECK(false) << "unknown catalogue material " << name;
  return kCatalogue[0];
}

}  // namespace

int SceneAssembler::TextureIndex(const std::string& kind, uint64_t variant) {
  const std::string key = kind + "#" + std::to_string(variant);
  const auto it = textures_.find(key);
  if (it != textures_.end()) return it->second;
  Texture t = MakeTextureByName(
      kind, slam::HashCombine(
                seed_, slam::HashCombine(variant, std::hash<std::string>()(kind))));
  t.name = kind + "_" + std::to_string(variant);
  scene_->textures.push_back(std::move(t));
  const int index = static_cast<int>(scene_->textures.size()) - 1;
  textures_[key] = index;
  return index;
}

int SceneAssembler::MaterialIndex(const std::string& name) {
  const auto it = materials_.find(name);
  if (it != materials_.end()) return it->second;
  const CatalogueEntry& e = Lookup(name);
  Material m = e.material;
  m.name = name;
  if (e.texture[0] != '\0') {
    // Facade variants get their own texture; other kinds share one.
    const uint64_t variant =
        std::string(e.texture) == "facade" ? static_cast<uint64_t>(name.back()) : 0;
    m.base_color_texture = TextureIndex(e.texture, variant);
  }
  const int index = scene_->AddMaterial(m);
  materials_[name] = index;
  return index;
}

float SceneAssembler::TileMetres(const std::string& name) const {
  return Lookup(name).tile_m;
}

MeshBuilder SceneAssembler::NewMesh(const std::string& name, uint32_t instance,
                                    ObjectClass object_class,
                                    const std::string& material) {
  Mesh& mesh = pending_.emplace_back();
  mesh.name = name;
  mesh.instance_id = instance;
  mesh.object_class = object_class;
  mesh.material = MaterialIndex(material);
  return MeshBuilder(&mesh, TileMetres(material));
}

size_t SceneAssembler::TriangleCount() const {
  size_t n = scene_->TriangleCount();
  for (const Mesh& m : pending_) n += m.triangles.size();
  return n;
}

void SceneAssembler::Finish() {
  for (Mesh& m : pending_) {
    if (!m.triangles.empty()) scene_->meshes.push_back(std::move(m));
  }
  pending_.clear();
}

}  // namespace ptisim::sim
