#pragma once
// Internal to sim/scene: shared state while the builders add parts to one
// Scene (materials by name, fresh instance ids, the seeded RNG).

#include <deque>
#include <map>
#include <string>

#include "sim/scene/mesh_builder.h"
#include "sim/scene/scene.h"
#include "slam/core/check.h"
#include "slam/core/random.h"

namespace ptisim::sim {

class SceneAssembler {
 public:
  SceneAssembler(Scene* scene, uint64_t seed) : scene_(scene), rng_(seed), seed_(seed) {}

  // Index of a catalogue material ("steel", "ceramic", "glass", "gravel",
  // "membrane", "concrete", "brick", "facade0".."facade3", "grass",
  // "asphalt", "aluminium", "paint_white", "paint_grey"), created on first use.
  int MaterialIndex(const std::string& name);
  // Physical size of one texture repeat of that material, metres.
  float TileMetres(const std::string& name) const;
  // A fresh instance id. The list limits of scene_spec.h keep the
  // procedural parts far below kMaxInstanceId.
  uint32_t NewInstance() {
    PTISIM_CHECK(next_instance_ <= kMaxInstanceId);
    return next_instance_++;
  }
  // Adds an empty mesh and returns a builder for it, textured at the
  // material's tile size. Builders stay valid until Finish().
  MeshBuilder NewMesh(const std::string& name, uint32_t instance,
                      ObjectClass object_class, const std::string& material);
  // Moves the non-empty meshes into the scene.
  void Finish();
  // Triangles in the scene and in the meshes not yet moved there.
  size_t TriangleCount() const;
  slam::Rng& rng() { return rng_; }
  Scene* scene() { return scene_; }

 private:
  int TextureIndex(const std::string& kind, uint64_t variant);

  Scene* scene_;
  slam::Rng rng_;
  uint64_t seed_;
  uint32_t next_instance_ = 1;
  std::map<std::string, int> materials_;
  std::map<std::string, int> textures_;
  std::deque<Mesh> pending_;  // deque: references survive push_back
};

// Parts, each in its own file.
void AddTower(const struct SceneSpec& spec, SceneAssembler* assembler);
// The stands; InputError when they would pass kMaxSceneTriangles.
void AddStands(const struct SceneSpec& spec, SceneAssembler* assembler);
void AddGround(const struct SceneSpec& spec, SceneAssembler* assembler);
void AddBackground(const struct SceneSpec& spec, SceneAssembler* assembler);

}  // namespace ptisim::sim
