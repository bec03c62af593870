// YAML reading of SceneSpec. Each reader call declares its field (key,
// default, range, meaning); docs/configuration.md is generated from them.

#include <filesystem>

#include "sim/scene/scene_spec.h"
#include "slam/core/text_file.h"

namespace ptisim::sim {
namespace {

using slam::FieldDoc;
using slam::YamlMap;

// Scenes that reach every field, for DescribeSceneSpec: the lists hold an
// item each.
constexpr const char* kExampleScene = R"(
tower:
  crossarms: [{height_m: 1.8, span_m: 0.9}]
stands: [{name: stand}]
models: [{path: model.glb}]
)";

// The list `key` of `map`, refused when it has more than `max` entries.
std::vector<YamlMap> BoundedList(const YamlMap& map, const std::string& key, size_t max,
                                 const FieldDoc& doc) {
  std::vector<YamlMap> list = map.MapList(key, doc);
  if (list.size() > max) {
    map.Fail(key, std::to_string(list.size()) + " entries; at most " +
                      std::to_string(max) + " are allowed");
  }
  return list;
}

InsulatorSpec ReadInsulator(const YamlMap& m, InsulatorSpec s) {
  s.discs = m.Int("discs", s.discs, 1, 40, "cap-and-pin discs in the string");
  s.disc_diameter_m =
      m.Number("disc_diameter_m", s.disc_diameter_m, 0.05, 1.0, "shed diameter");
  s.pitch_m = m.Number("pitch_m", s.pitch_m, 0.03, 0.5,
                       "axial spacing of the discs (also scales cap, pin and shed)");
  s.material = m.Choice("material", s.material, {"ceramic", "glass"},
                        "brown-glazed porcelain (GGX roughness 0.08) or dark green "
                        "toughened glass (0.03)");
  s.tilt_deg = m.Number("tilt_deg", s.tilt_deg, -60.0, 60.0,
                        "swing from vertical along the conductor direction");
  s.fittings = m.Bool("fittings", s.fittings,
                      "link fitting above and suspension clamp below (class fitting)");
  m.Finish();
  return s;
}

CrossarmSpec ReadCrossarm(const YamlMap& a, const TowerSpec& t) {
  CrossarmSpec c;
  c.height_m = a.Number("height_m", 0.1, 150.0,
                        "height of the lower chords, at most body_height_m");
  if (c.height_m > t.body_height_m)
    a.Fail("height_m", "crossarm above the body top (body_height_m)");
  c.span_m = a.Number("span_m", 0.05, 30.0, "tip distance from the axis, each side");
  c.depth_m =
      a.Number("depth_m", 0.2 * c.span_m, 0.02, 5.0, {"chord spacing", "0.2 x span_m"});
  c.strings = a.Bool("strings", c.strings, "a string hangs from each tip");
  a.Finish();
  return c;
}

TowerSpec ReadTower(const YamlMap& m) {
  TowerSpec t;
  t.type = m.Choice("type", t.type, {"t_type", "double_circuit"},
                    "a label; the geometry follows the fields");
  t.body_height_m = m.Number("body_height_m", t.body_height_m, 0.3, 120.0,
                             "height of the tapered lattice body");
  t.base_width_m =
      m.Number("base_width_m", t.base_width_m, 0.05, 30.0, "leg spread at the ground");
  t.top_width_m = m.Number("top_width_m", t.top_width_m, 0.02, 30.0,
                           "leg spread at the body top, at most base_width_m");
  t.panels = m.Int("panels", t.panels, 1, 60,
                   "X-braced panels up the body (shorter towards the top)");
  t.leg_m = m.Number("leg_m", t.leg_m, 0.005, 0.5,
                     "angle-steel width of the main legs and chords");
  t.brace_m =
      m.Number("brace_m", t.brace_m, 0.003, 0.5, "angle-steel width of the bracing");
  t.thickness_m =
      m.Number("thickness_m", t.thickness_m, 0.001, 0.05, "angle-steel thickness");
  t.peak_height_m =
      m.Number("peak_height_m", t.body_height_m, 0.0, 150.0,
               {"apex of the ground-wire peak; at or below the body top: no peak",
                "body_height_m"});
  t.peak_string = m.Bool("peak_string", t.peak_string,
                         "a short arm off the peak carries a string (T-type top phase)");
  for (const YamlMap& a : BoundedList(m, "crossarms", kMaxCrossarms,
                                      "crossarm pairs, each side of the body"))
    t.crossarms.push_back(ReadCrossarm(a, t));
  t.insulator = ReadInsulator(
      m.MapOrEmpty("insulator", "the string every hang point carries (3 x XP-70)"),
      t.insulator);
  if (t.top_width_m > t.base_width_m)
    m.Fail("top_width_m", "must not exceed base_width_m");
  m.Finish();
  return t;
}

GeodeticAnchor ReadAnchor(const YamlMap& anchor, GeodeticAnchor a) {
  a.latitude_deg =
      anchor.Number("latitude_deg", a.latitude_deg, -90.0, 90.0, "WGS84 latitude, north");
  a.longitude_deg = anchor.Number("longitude_deg", a.longitude_deg, -180.0, 180.0,
                                  "WGS84 longitude, east");
  a.altitude_m = anchor.Number("altitude_m", a.altitude_m, -500.0, 9000.0,
                               "ellipsoidal height of the tower base");
  a.heading_deg = anchor.Number("heading_deg", a.heading_deg, -360.0, 360.0,
                                "crossarm direction, clockwise from north");
  anchor.Finish();
  return a;
}

StandSpec ReadStand(const YamlMap& m) {
  StandSpec st;
  st.name = m.String("name", FieldDoc("component name (its string is NAME_insulator)"));
  st.base = m.Vector3("base", st.base, "foot of the post, tower frame");
  st.height_m = m.Number("height_m", st.height_m, 0.2, 60.0,
                         "height of the arm the string hangs from");
  st.arm_m = m.Number("arm_m", st.arm_m, 0.05, 10.0, "arm length");
  st.yaw_deg =
      m.Number("yaw_deg", st.yaw_deg, -360.0, 360.0, "arm direction, about +z from +y");
  m.Finish();
  return st;
}

ConductorSpec ReadConductors(const YamlMap& c, ConductorSpec s) {
  s.enabled = c.Bool("enabled", s.enabled,
                     "hang a conductor from every crossarm string, both ways along y");
  s.length_m = c.Number("length_m", s.length_m, 0.5, 500.0, "horizontal run each way");
  s.sag_m = c.Number("sag_m", s.sag_m, 0.0, 50.0, "mid-span sag (parabolic)");
  s.radius_m = c.Number("radius_m", s.radius_m, 0.002, 0.1, "conductor radius");
  s.dampers =
      c.Bool("dampers", s.dampers, "Stockbridge dampers near each clamp (class fitting)");
  s.ground_wire = c.Bool("ground_wire", s.ground_wire, "a shield wire from the peak");
  c.Finish();
  return s;
}

GroundSpec ReadGround(const YamlMap& g, GroundSpec s) {
  s.type = g.Choice("type", s.type, {"roof", "field"},
                    "roof (membrane, gravel bed, parapet, roof units, stair house, "
                    "street below) or field (grass, stones, sheds)");
  s.size_m =
      g.Number("size_m", s.size_m, 2.0, 5000.0, "side of the roof or field square");
  s.gravel_bed_m = g.Number("gravel_bed_m", s.gravel_bed_m, 0.0, 5000.0,
                            "side of the gravel square around the tower (roof)");
  s.parapet_height_m = g.Number("parapet_height_m", s.parapet_height_m, 0.0, 5.0,
                                "parapet wall height (roof; 0: none)");
  s.street_depth_m = g.Number("street_depth_m", s.street_depth_m, 0.0, 300.0,
                              "street level below the roof (roof; 0: none)");
  s.clutter = g.Int("clutter", s.clutter, 0, 500,
                    "roof units or field objects placed at random (seeded)");
  g.Finish();
  return s;
}

BackgroundSpec ReadBackground(const YamlMap& b, BackgroundSpec s) {
  s.buildings = b.Int("buildings", s.buildings, 0, 1000,
                      "buildings spread around the site, facing it");
  s.min_distance_m = b.Number("min_distance_m", s.min_distance_m, 1.0, 1e4,
                              "nearest distance of their near faces from the tower");
  s.max_distance_m = b.Number("max_distance_m", s.max_distance_m, 1.0, 1e4,
                              "farthest distance, at least min_distance_m");
  s.min_height_m = b.Number("min_height_m", s.min_height_m, 0.5, 1000.0,
                            "lowest height above the roof or field");
  s.max_height_m = b.Number("max_height_m", s.max_height_m, 0.5, 1000.0,
                            "highest, at least min_height_m");
  if (s.max_distance_m < s.min_distance_m) {
    b.Fail("max_distance_m", "must be at least min_distance_m");
  }
  if (s.max_height_m < s.min_height_m) {
    b.Fail("max_height_m", "must be at least min_height_m");
  }
  b.Finish();
  return s;
}

ModelSpec ReadModel(const YamlMap& m) {
  ModelSpec model;
  model.path = m.String("path", FieldDoc(".gltf or .glb, relative to the scene file"));
  model.position =
      m.Vector3("position", model.position, "where the model's origin goes, tower frame");
  model.yaw_deg = m.Number("yaw_deg", 0.0, -360.0, 360.0, "rotation about +z");
  model.scale = m.Number("scale", 1.0, 1e-6, 1e6, "uniform scale");
  model.object_class = m.Choice(
      "class", model.object_class,
      {"insulator", "tower", "conductor", "fitting", "ground", "background"},
      "class of meshes whose node names none (node extras or a class word in the "
      "node name take precedence)");
  m.Finish();
  return model;
}

SceneSpec ReadSceneSpec(const YamlMap& root) {
  SceneSpec s;
  s.file = root.file();
  s.name = root.String("name", std::filesystem::path(root.file()).stem().string(),
                       {"scene name used in outputs", "file name"});
  s.anchor = ReadAnchor(
      root.MapOrEmpty("anchor", "WGS84 position of the tower base centre"), s.anchor);
  s.tower = ReadTower(root.Map("tower", "the lattice tower"));
  for (const YamlMap& m : BoundedList(root, "stands", kMaxStands,
                                      "steel stands, each carrying one more string"))
    s.stands.push_back(ReadStand(m));
  s.conductors = ReadConductors(
      root.MapOrEmpty("conductors", "conductors hung from the crossarm strings"),
      s.conductors);
  s.ground = ReadGround(root.MapOrEmpty("ground", "what the tower stands on"), s.ground);
  s.background = ReadBackground(
      root.MapOrEmpty("background", "buildings around the site"), s.background);
  for (const YamlMap& m :
       BoundedList(root, "models", kMaxModels, "glTF models merged into the scene"))
    s.models.push_back(ReadModel(m));
  root.Finish();
  return s;
}

}  // namespace

SceneSpec ParseSceneSpec(const std::string& text, const std::string& name,
                         const std::vector<slam::YamlOverride>& overrides) {
  return ReadSceneSpec(YamlMap::Parse(text, name, overrides, "scene."));
}

SceneSpec LoadSceneSpec(const std::string& path,
                        const std::vector<slam::YamlOverride>& overrides) {
  return ParseSceneSpec(slam::ReadTextFile(path), path, overrides);
}

slam::FieldLog DescribeSceneSpec() {
  auto log = std::make_shared<slam::FieldLog>();
  ReadSceneSpec(YamlMap::Describe(kExampleScene, "<example scene>", log));
  return *log;
}

}  // namespace ptisim::sim
