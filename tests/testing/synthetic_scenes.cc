#include "tests/testing/synthetic_scenes.h"

#include <cmath>

#include "sim/scene/mesh_builder.h"

namespace ptisim::testing {

sim::Scene MakePlaneScene(double distance_m, double size_m) {
  sim::Scene scene;
  scene.name = "plane";
  sim::Material m;
  m.base_color = {0.5f, 0.5f, 0.5f};
  scene.AddMaterial(m);
  sim::Mesh mesh;
  mesh.name = "plane";
  mesh.instance_id = 1;
  mesh.object_class = sim::ObjectClass::kGround;
  sim::MeshBuilder b(&mesh);
  const float x = static_cast<float>(distance_m), h = static_cast<float>(0.5 * size_m);
  b.AddQuad({x, h, -h}, {x, -h, -h}, {x, -h, h}, {x, h, h});
  scene.meshes.push_back(mesh);
  sim::ComputeComponents(&scene);
  return scene;
}

sim::Scene MakeSphereScene(const Eigen::Vector3d& centre, double radius_m) {
  sim::Scene scene;
  scene.name = "sphere";
  sim::Material m;
  m.base_color = {0.8f, 0.2f, 0.2f};
  scene.AddMaterial(m);
  sim::Mesh mesh;
  mesh.name = "sphere";
  mesh.instance_id = 7;
  mesh.object_class = sim::ObjectClass::kInsulator;
  sim::MeshBuilder b(&mesh);
  std::vector<Eigen::Vector2f> profile;
  const int rings = 200;
  for (int i = 0; i <= rings; ++i) {
    const double theta = M_PI * i / rings;  // from the north pole down
    profile.emplace_back(static_cast<float>(radius_m * std::sin(theta)),
                         static_cast<float>(radius_m * (1.0 - std::cos(theta))));
  }
  b.AddLathe(centre.cast<float>() + Eigen::Vector3f(0, 0, static_cast<float>(radius_m)),
             Eigen::Vector3f(0, 0, -1), profile, 400);
  scene.meshes.push_back(mesh);
  sim::ComputeComponents(&scene);
  return scene;
}

sim::Scene MakeTwoBoxScene() {
  sim::Scene scene;
  scene.name = "two_boxes";
  sim::Texture t;
  t.name = "checker";
  t.width = t.height = 8;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const uint8_t v = ((x + y) % 2) ? 230 : 20;
      t.srgb.insert(t.srgb.end(), {v, static_cast<uint8_t>(v / 2), 40});
    }
  }
  t.BuildMips();
  scene.textures.push_back(t);
  sim::Material steel;
  steel.name = "steel";
  steel.metallic = 1.0f;
  steel.roughness = 0.35f;
  steel.base_color = {0.6f, 0.6f, 0.62f};
  sim::Material painted;
  painted.name = "painted";
  painted.base_color_texture = 0;
  painted.roughness = 0.7f;
  painted.specular = 0.4f;
  scene.AddMaterial(steel);
  scene.AddMaterial(painted);
  const struct {
    const char* name;
    uint32_t id;
    sim::ObjectClass cls;
    int material;
    Eigen::Vector3f lo, hi;
  } boxes[] = {{"tower_box", 3, sim::ObjectClass::kTower, 0, {0, 0, 0}, {1, 1, 2}},
               {"insulator_box",
                9,
                sim::ObjectClass::kInsulator,
                1,
                {2, 0, 0},
                {2.5f, 0.5f, 0.5f}}};
  for (const auto& box : boxes) {
    sim::Mesh mesh;
    mesh.name = box.name;
    mesh.instance_id = box.id;
    mesh.object_class = box.cls;
    mesh.material = box.material;
    sim::MeshBuilder(&mesh, 0.5f).AddBox(box.lo, box.hi);
    scene.meshes.push_back(mesh);
  }
  sim::ComputeComponents(&scene);
  return scene;
}

std::string DefaultScenePath() { return "scenes/miniature_t_tower.yaml"; }

}  // namespace ptisim::testing
