#pragma once
// The scene description a scene YAML file holds (docs/configuration.md lists
// every field, generated from the reader). BuildScene() in scene_builder.h
// turns it into triangles.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/scene/scene.h"
#include "slam/core/yaml_reader.h"

namespace ptisim::sim {

// A suspension insulator string of cap-and-pin discs (35 kV: 3 x XP-70).
struct InsulatorSpec {
  int discs = 3;                     // number of discs
  double disc_diameter_m = 0.255;    // shed diameter
  double pitch_m = 0.146;            // axial spacing of discs
  std::string material = "ceramic";  // "ceramic" (glazed porcelain) or "glass"
  double tilt_deg = 0.0;             // swing from vertical, about the conductor direction
  bool fittings = true;              // link fitting on top, suspension clamp below
};

// One lattice crossarm pair, left (-x) and right (+x) of the body.
struct CrossarmSpec {
  double height_m = 2.0;  // height of the lower chords above the base
  double span_m = 1.0;    // tip distance from the tower axis, each side
  double depth_m = 0.2;   // chord spacing across the arm
  bool strings = true;    // an insulator string hangs from each tip
};

struct TowerSpec {
  std::string type = "t_type";  // "t_type" or "double_circuit": naming only
  double body_height_m = 2.0;   // height of the tapered lattice body
  double base_width_m = 0.7;    // leg spread at the ground
  double top_width_m = 0.25;    // leg spread at the body top
  int panels = 6;               // bracing panels up the body
  double leg_m = 0.03;          // angle-steel leg width of the main legs
  double brace_m = 0.018;       // angle-steel leg width of bracing members
  double thickness_m = 0.004;   // angle-steel thickness
  double peak_height_m = 2.3;   // apex height (ground-wire peak); <= body height: none
  bool peak_string = false;     // an insulator string hangs from a short arm at the peak
  std::vector<CrossarmSpec> crossarms;
  InsulatorSpec insulator;
};

// A steel stand on the ground carrying one more insulator string (the extra
// insulators of Section 4.4, so geo-positioning sees >= 3 objects).
struct StandSpec {
  std::string name = "stand";
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // foot of the post, metres
  double height_m = 1.5;  // height of the arm the string hangs from
  double arm_m = 0.35;    // horizontal arm length towards +y
  double yaw_deg = 0.0;   // arm direction, degrees about +z from +y
};

struct ConductorSpec {
  bool enabled = false;    // conductors from every crossarm string
  double length_m = 40.0;  // horizontal run each way along +-y
  double sag_m = 1.0;      // mid-span sag
  double radius_m = 0.012;
  bool dampers = true;       // Stockbridge dampers near the clamps
  bool ground_wire = false;  // a shield wire from the tower peak
};

struct GroundSpec {
  std::string type = "roof";      // "roof" (gravel bed, membrane, parapet) or "field"
  double size_m = 18.0;           // side of the roof or field square
  double gravel_bed_m = 7.0;      // side of the gravel square around the tower (roof)
  double parapet_height_m = 1.0;  // roof edge wall height (roof)
  double street_depth_m = 18.0;   // street level below the roof (roof)
  int clutter = 10;               // roof units, vents, crates / field stones and sheds
};

struct BackgroundSpec {
  int buildings = 28;            // number of buildings around the site
  double min_distance_m = 22.0;  // nearest building face from the tower
  double max_distance_m = 60.0;  // farthest
  double min_height_m = 6.0;     // above the ground or roof level
  double max_height_m = 30.0;
};

// A glTF model placed into the scene (merged after the procedural parts).
struct ModelSpec {
  std::string path;  // .gltf or .glb, relative to the scene file
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // metres, tower frame
  double yaw_deg = 0.0;                                // about +z
  double scale = 1.0;
  std::string object_class = "background";  // class when the file names none
};

// Most entries a scene file may list in each list, checked when it is read.
constexpr size_t kMaxCrossarms = 16;  // tower.crossarms
constexpr size_t kMaxStands = 1000;   // stands
constexpr size_t kMaxModels = 256;    // models

struct SceneSpec {
  std::string name = "scene";
  std::string file;  // where it was read from, for messages and relative paths
  GeodeticAnchor anchor;
  TowerSpec tower;
  std::vector<StandSpec> stands;
  ConductorSpec conductors;
  GroundSpec ground;
  BackgroundSpec background;
  std::vector<ModelSpec> models;
};

// Reads a scene file; `overrides` are `--set scene.X=V` options. Throws
// slam::InputError naming file, line and field for anything malformed.
SceneSpec LoadSceneSpec(const std::string& path,
                        const std::vector<slam::YamlOverride>& overrides = {});
// Same from text (tests); `name` stands for the file name in messages.
SceneSpec ParseSceneSpec(const std::string& text, const std::string& name,
                         const std::vector<slam::YamlOverride>& overrides = {});
// Every field the reader reads, as it declares them, for the generated
// reference (slam/core/field_docs.h): read from built-in example scenes.
slam::FieldLog DescribeSceneSpec();

}  // namespace ptisim::sim
