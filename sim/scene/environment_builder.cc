// Everything around the tower: the roof (gravel bed, membrane, parapet, roof
// units) or a field, the street below, and background buildings. These give
// a feature-based SLAM texture in every direction.

#include <cmath>
#include <string>

#include "sim/scene/mesh_builder.h"
#include "sim/scene/scene_assembler.h"
#include "sim/scene/scene_spec.h"

namespace ptisim::sim {
namespace {

using Eigen::Vector3f;

// Horizontal square of side `size` centred on the origin at height z.
void AddSquare(MeshBuilder* m, double size, double z) {
  const double h = 0.5 * size;
  m->AddQuad(Vec3f(-h, -h, z), Vec3f(h, -h, z), Vec3f(h, h, z), Vec3f(-h, h, z));
}

// Four walls of thickness `thick` along the edge of a square of side `size`.
void AddParapet(MeshBuilder* wall, MeshBuilder* coping, double size, double height) {
  const double h = 0.5 * size, thick = 0.25;
  const Vector3f lo[4] = {Vec3f(-h, -h, 0), Vec3f(-h, h - thick, 0),
                          Vec3f(-h, -h + thick, 0), Vec3f(h - thick, -h + thick, 0)};
  const Vector3f hi[4] = {Vec3f(h, -h + thick, height), Vec3f(h, h, height),
                          Vec3f(-h + thick, h - thick, height),
                          Vec3f(h, h - thick, height)};
  for (int i = 0; i < 4; ++i) {
    wall->AddBox(lo[i], hi[i]);
    coping->AddBox(lo[i] + Vec3f(-0.03, -0.03, height), hi[i] + Vec3f(0.03, 0.03, 0.06));
  }
}

// Roof units (air handlers, vents, crates, a stair house) placed at random
// outside `keep_clear_m` of the tower and inside the parapet.
void AddRoofClutter(const SceneSpec& spec, SceneAssembler* a) {
  slam::Rng& rng = a->rng();
  const double half = 0.5 * spec.ground.size_m - 0.8;
  const double keep_clear = 0.5 * spec.ground.gravel_bed_m + 0.6;
  const uint32_t id = a->NewInstance();
  MeshBuilder units =
      a->NewMesh("roof_units", id, ObjectClass::kBackground, "paint_grey");
  MeshBuilder vents =
      a->NewMesh("roof_vents", id, ObjectClass::kBackground, "paint_white");
  MeshBuilder house = a->NewMesh("stair_house", id, ObjectClass::kBackground, "brick");
  MeshBuilder slabs = a->NewMesh("roof_slabs", id, ObjectClass::kBackground, "concrete");
  // The stair house sits in one corner.
  const double s = std::max(1.0, 0.14 * spec.ground.size_m);
  if (half > keep_clear + s)
    house.AddBox(Vec3f(half - s, half - 0.8 * s, 0), Vec3f(half, half, 2.6));
  for (int i = 0, placed = 0;
       placed < spec.ground.clutter && i < 50 * spec.ground.clutter; ++i) {
    const double x = rng.Uniform(-half, half), y = rng.Uniform(-half, half);
    if (std::max(std::abs(x), std::abs(y)) < keep_clear) continue;
    if (x > half - s - 0.5 && y > half - 0.8 * s - 0.5) continue;  // the stair house
    const double yaw = rng.Uniform(0.0, 90.0);
    switch (placed % 4) {
      case 0:
        units.AddOrientedBox(Vec3f(x, y, 0.45),
                             Vec3f(rng.Uniform(0.4, 0.8), rng.Uniform(0.3, 0.6), 0.45),
                             static_cast<float>(yaw));
        break;
      case 1:
        vents.AddCylinder(Vec3f(x, y, 0), Vec3f(x, y, rng.Uniform(0.4, 1.1)),
                          rng.Uniform(0.08, 0.2), 16);
        break;
      case 2:
        slabs.AddOrientedBox(Vec3f(x, y, 0.06), Vec3f(0.3, 0.3, 0.06),
                             static_cast<float>(yaw));
        break;
      default:
        units.AddOrientedBox(Vec3f(x, y, 0.25),
                             Vec3f(rng.Uniform(0.2, 0.4), rng.Uniform(0.2, 0.4), 0.25),
                             static_cast<float>(yaw));
    }
    ++placed;
  }
}

void AddFieldClutter(const SceneSpec& spec, SceneAssembler* a) {
  slam::Rng& rng = a->rng();
  const double half = 0.5 * spec.ground.size_m;
  const uint32_t id = a->NewInstance();
  MeshBuilder stones =
      a->NewMesh("field_stones", id, ObjectClass::kBackground, "concrete");
  MeshBuilder sheds = a->NewMesh("field_sheds", id, ObjectClass::kBackground, "brick");
  for (int i = 0; i < spec.ground.clutter; ++i) {
    const double r = rng.Uniform(4.0, 0.8 * half), phi = rng.Uniform(0, 2 * M_PI);
    const double x = r * std::cos(phi), y = r * std::sin(phi);
    if (i % 5 == 4) {
      sheds.AddOrientedBox(Vec3f(x, y, 1.2),
                           Vec3f(rng.Uniform(1.5, 3), rng.Uniform(1.5, 3), 1.2),
                           static_cast<float>(rng.Uniform(0, 90)));
    } else {
      const double s = rng.Uniform(0.15, 0.5);
      stones.AddOrientedBox(Vec3f(x, y, 0.5 * s), Vec3f(s, 0.8 * s, 0.5 * s),
                            static_cast<float>(rng.Uniform(0, 90)));
    }
  }
}

}  // namespace

void AddGround(const SceneSpec& spec, SceneAssembler* a) {
  const GroundSpec& g = spec.ground;
  const uint32_t id = a->NewInstance();
  if (g.type == "field") {
    MeshBuilder grass = a->NewMesh("field", id, ObjectClass::kGround, "grass");
    AddSquare(&grass, g.size_m, 0.0);
    AddFieldClutter(spec, a);
    return;
  }
  MeshBuilder membrane = a->NewMesh("roof", id, ObjectClass::kGround, "membrane");
  AddSquare(&membrane, g.size_m, 0.0);
  if (g.gravel_bed_m > 0) {
    MeshBuilder gravel = a->NewMesh("gravel_bed", id, ObjectClass::kGround, "gravel");
    AddSquare(&gravel, g.gravel_bed_m, 0.015);
    MeshBuilder kerb = a->NewMesh("gravel_kerb", id, ObjectClass::kGround, "concrete");
    const double h = 0.5 * g.gravel_bed_m;
    kerb.AddBox(Vec3f(-h - 0.08, -h - 0.08, 0), Vec3f(h + 0.08, -h, 0.05));
    kerb.AddBox(Vec3f(-h - 0.08, h, 0), Vec3f(h + 0.08, h + 0.08, 0.05));
    kerb.AddBox(Vec3f(-h - 0.08, -h, 0), Vec3f(-h, h, 0.05));
    kerb.AddBox(Vec3f(h, -h, 0), Vec3f(h + 0.08, h, 0.05));
  }
  if (g.parapet_height_m > 0) {
    MeshBuilder wall = a->NewMesh("parapet", id, ObjectClass::kGround, "brick");
    MeshBuilder coping =
        a->NewMesh("parapet_coping", id, ObjectClass::kGround, "concrete");
    AddParapet(&wall, &coping, g.size_m, g.parapet_height_m);
  }
  if (g.street_depth_m > 0) {
    MeshBuilder street =
        a->NewMesh("street", a->NewInstance(), ObjectClass::kBackground, "asphalt");
    AddSquare(&street, 20.0 * g.size_m + 4.0 * spec.background.max_distance_m,
              -g.street_depth_m);
  }
  AddRoofClutter(spec, a);
}

void AddBackground(const SceneSpec& spec, SceneAssembler* a) {
  const BackgroundSpec& b = spec.background;
  slam::Rng& rng = a->rng();
  const double base_z = spec.ground.type == "roof" ? -spec.ground.street_depth_m : 0.0;
  for (int i = 0; i < b.buildings; ++i) {
    const double phi = 2 * M_PI * (i + rng.Uniform(-0.3, 0.3)) / std::max(1, b.buildings);
    const double dist = rng.Uniform(b.min_distance_m, b.max_distance_m);
    const double w = rng.Uniform(0.55, 0.95) * dist * 2 * M_PI / std::max(6, b.buildings);
    const double depth = rng.Uniform(8.0, 16.0);
    const double top = rng.Uniform(b.min_height_m, b.max_height_m);
    const std::string facade = "facade" + std::to_string(rng.UniformInt(0, 3));
    const uint32_t id = a->NewInstance();
    MeshBuilder walls =
        a->NewMesh("building_" + std::to_string(i), id, ObjectClass::kBackground, facade);
    // Facing the tower: yaw so the local +x face looks at the origin.
    const Vector3f centre =
        Vec3f((dist + 0.5 * depth) * std::cos(phi), (dist + 0.5 * depth) * std::sin(phi),
              0.5 * (base_z + top));
    walls.AddOrientedBox(centre, Vec3f(0.5 * depth, 0.5 * w, 0.5 * (top - base_z)),
                         static_cast<float>(phi * 180.0 / M_PI));
  }
}

}  // namespace ptisim::sim
