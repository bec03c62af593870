// YAML reading of SceneSpec; every field is documented in scenes/README.md.

#include <filesystem>

#include "sim/scene/scene_spec.h"
#include "slam/core/text_file.h"

namespace ptisim::sim {
namespace {

using slam::YamlMap;

// The list `key` of `map`, refused when it has more than `max` entries.
std::vector<YamlMap> BoundedList(const YamlMap& map, const std::string& key, size_t max) {
  std::vector<YamlMap> list = map.MapList(key);
  if (list.size() > max) {
    map.Fail(key, std::to_string(list.size()) + " entries; at most " +
                      std::to_string(max) + " are allowed");
  }
  return list;
}

InsulatorSpec ReadInsulator(const YamlMap& m, InsulatorSpec s) {
  s.discs = m.Int("discs", s.discs, 1, 40);
  s.disc_diameter_m = m.Number("disc_diameter_m", s.disc_diameter_m, 0.05, 1.0);
  s.pitch_m = m.Number("pitch_m", s.pitch_m, 0.03, 0.5);
  s.material = m.Choice("material", s.material, {"ceramic", "glass"});
  s.tilt_deg = m.Number("tilt_deg", s.tilt_deg, -60.0, 60.0);
  s.fittings = m.Bool("fittings", s.fittings);
  m.Finish();
  return s;
}

TowerSpec ReadTower(const YamlMap& m) {
  TowerSpec t;
  t.type = m.Choice("type", t.type, {"t_type", "double_circuit"});
  t.body_height_m = m.Number("body_height_m", t.body_height_m, 0.3, 120.0);
  t.base_width_m = m.Number("base_width_m", t.base_width_m, 0.05, 30.0);
  t.top_width_m = m.Number("top_width_m", t.top_width_m, 0.02, 30.0);
  t.panels = m.Int("panels", t.panels, 1, 60);
  t.leg_m = m.Number("leg_m", t.leg_m, 0.005, 0.5);
  t.brace_m = m.Number("brace_m", t.brace_m, 0.003, 0.5);
  t.thickness_m = m.Number("thickness_m", t.thickness_m, 0.001, 0.05);
  t.peak_height_m = m.Number("peak_height_m", t.body_height_m, 0.0, 150.0);
  t.peak_string = m.Bool("peak_string", t.peak_string);
  for (const YamlMap& a : BoundedList(m, "crossarms", kMaxCrossarms)) {
    CrossarmSpec c;
    c.height_m = a.Number("height_m", 0.1, 150.0);
    if (c.height_m > t.body_height_m)
      a.Fail("height_m", "crossarm above the body top (body_height_m)");
    c.span_m = a.Number("span_m", 0.05, 30.0);
    c.depth_m = a.Number("depth_m", 0.2 * c.span_m, 0.02, 5.0);
    c.strings = a.Bool("strings", c.strings);
    a.Finish();
    t.crossarms.push_back(c);
  }
  t.insulator = ReadInsulator(m.MapOrEmpty("insulator"), t.insulator);
  if (t.top_width_m > t.base_width_m)
    m.Fail("top_width_m", "must not exceed base_width_m");
  m.Finish();
  return t;
}

}  // namespace

SceneSpec ParseSceneSpec(const std::string& text, const std::string& name,
                         const std::vector<slam::YamlOverride>& overrides) {
  const YamlMap root = YamlMap::Parse(text, name, overrides, "scene.");
  SceneSpec s;
  s.file = name;
  s.name = root.String("name", std::filesystem::path(name).stem().string());

  const YamlMap anchor = root.MapOrEmpty("anchor");
  s.anchor.latitude_deg =
      anchor.Number("latitude_deg", s.anchor.latitude_deg, -90.0, 90.0);
  s.anchor.longitude_deg =
      anchor.Number("longitude_deg", s.anchor.longitude_deg, -180.0, 180.0);
  s.anchor.altitude_m = anchor.Number("altitude_m", s.anchor.altitude_m, -500.0, 9000.0);
  s.anchor.heading_deg =
      anchor.Number("heading_deg", s.anchor.heading_deg, -360.0, 360.0);
  anchor.Finish();

  s.tower = ReadTower(root.Map("tower"));

  for (const YamlMap& m : BoundedList(root, "stands", kMaxStands)) {
    StandSpec st;
    st.name = m.String("name");
    st.base = m.Vector3("base", st.base);
    st.height_m = m.Number("height_m", st.height_m, 0.2, 60.0);
    st.arm_m = m.Number("arm_m", st.arm_m, 0.05, 10.0);
    st.yaw_deg = m.Number("yaw_deg", st.yaw_deg, -360.0, 360.0);
    m.Finish();
    s.stands.push_back(st);
  }

  const YamlMap c = root.MapOrEmpty("conductors");
  s.conductors.enabled = c.Bool("enabled", s.conductors.enabled);
  s.conductors.length_m = c.Number("length_m", s.conductors.length_m, 0.5, 500.0);
  s.conductors.sag_m = c.Number("sag_m", s.conductors.sag_m, 0.0, 50.0);
  s.conductors.radius_m = c.Number("radius_m", s.conductors.radius_m, 0.002, 0.1);
  s.conductors.dampers = c.Bool("dampers", s.conductors.dampers);
  s.conductors.ground_wire = c.Bool("ground_wire", s.conductors.ground_wire);
  c.Finish();

  const YamlMap g = root.MapOrEmpty("ground");
  s.ground.type = g.Choice("type", s.ground.type, {"roof", "field"});
  s.ground.size_m = g.Number("size_m", s.ground.size_m, 2.0, 5000.0);
  s.ground.gravel_bed_m = g.Number("gravel_bed_m", s.ground.gravel_bed_m, 0.0, 5000.0);
  s.ground.parapet_height_m =
      g.Number("parapet_height_m", s.ground.parapet_height_m, 0.0, 5.0);
  s.ground.street_depth_m =
      g.Number("street_depth_m", s.ground.street_depth_m, 0.0, 300.0);
  s.ground.clutter = g.Int("clutter", s.ground.clutter, 0, 500);
  g.Finish();

  const YamlMap b = root.MapOrEmpty("background");
  s.background.buildings = b.Int("buildings", s.background.buildings, 0, 1000);
  s.background.min_distance_m =
      b.Number("min_distance_m", s.background.min_distance_m, 1.0, 1e4);
  s.background.max_distance_m =
      b.Number("max_distance_m", s.background.max_distance_m, 1.0, 1e4);
  s.background.min_height_m =
      b.Number("min_height_m", s.background.min_height_m, 0.5, 1000.0);
  s.background.max_height_m =
      b.Number("max_height_m", s.background.max_height_m, 0.5, 1000.0);
  if (s.background.max_distance_m < s.background.min_distance_m) {
    b.Fail("max_distance_m", "must be at least min_distance_m");
  }
  if (s.background.max_height_m < s.background.min_height_m) {
    b.Fail("max_height_m", "must be at least min_height_m");
  }
  b.Finish();

  for (const YamlMap& m : BoundedList(root, "models", kMaxModels)) {
    ModelSpec model;
    model.path = m.String("path");
    model.position = m.Vector3("position", model.position);
    model.yaw_deg = m.Number("yaw_deg", 0.0, -360.0, 360.0);
    model.scale = m.Number("scale", 1.0, 1e-6, 1e6);
    model.object_class =
        m.Choice("class", model.object_class,
                 {"insulator", "tower", "conductor", "fitting", "ground", "background"});
    m.Finish();
    s.models.push_back(model);
  }
  root.Finish();
  return s;
}

SceneSpec LoadSceneSpec(const std::string& path,
                        const std::vector<slam::YamlOverride>& overrides) {
  return ParseSceneSpec(slam::ReadTextFile(path), path, overrides);
}

}  // namespace ptisim::sim
