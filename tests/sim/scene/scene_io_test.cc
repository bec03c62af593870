#include <string>

#include <gtest/gtest.h>

#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/error.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::sim {
namespace {

constexpr const char* kMinimal = R"(name: mini
tower:
  body_height_m: 2.0
  crossarms:
    - {height_m: 1.8, span_m: 0.9}
)";

using testing::ExpectInputError;

TEST(SceneSpec, ParsesMinimalFileWithDefaults) {
  const SceneSpec s = ParseSceneSpec(kMinimal, "mini.yaml");
  EXPECT_EQ(s.name, "mini");
  ASSERT_EQ(s.tower.crossarms.size(), 1u);
  EXPECT_DOUBLE_EQ(s.tower.crossarms[0].span_m, 0.9);
  EXPECT_EQ(s.tower.insulator.discs, 3);
  EXPECT_EQ(s.ground.type, "roof");
}

TEST(SceneSpec, MalformedValueNamesFileLineAndField) {
  const std::string text = "name: x\ntower:\n  body_height_m: 2.0\n  panels: many\n";
  ExpectInputError([&] { ParseSceneSpec(text, "bad.yaml"); },
                   {"bad.yaml:4", "tower.panels", "number"});
}

TEST(SceneSpec, OutOfRangeValueNamesTheRange) {
  const std::string text = "tower:\n  body_height_m: -3\n";
  ExpectInputError([&] { ParseSceneSpec(text, "r.yaml"); },
                   {"r.yaml:2", "tower.body_height_m", "outside"});
}

TEST(SceneSpec, UnknownFieldIsRejected) {
  const std::string text = std::string(kMinimal) + "grund:\n  type: roof\n";
  ExpectInputError([&] { ParseSceneSpec(text, "u.yaml"); },
                   {"u.yaml:7", "grund", "unknown field"});
}

TEST(SceneSpec, SyntaxErrorNamesLine) {
  const std::string text = "tower:\n  body_height_m: [2.0\n  panels: 3\n";
  ExpectInputError([&] { ParseSceneSpec(text, "s.yaml"); }, {"s.yaml:", "syntax"});
}

TEST(SceneSpec, BadChoiceListsChoices) {
  const std::string text = std::string(kMinimal) + "ground:\n  type: lava\n";
  ExpectInputError([&] { ParseSceneSpec(text, "c.yaml"); },
                   {"ground.type", "roof, field"});
}

TEST(SceneSpec, MissingFileIsAnInputError) {
  ExpectInputError([] { LoadSceneSpec("/nonexistent/scene.yaml"); },
                   {"/nonexistent/scene.yaml"});
}

TEST(SceneSpec, OverridesApplyAndAreChecked) {
  const SceneSpec s =
      ParseSceneSpec(kMinimal, "mini.yaml", {{"scene.tower.panels", "9"}});
  EXPECT_EQ(s.tower.panels, 9);
  ExpectInputError(
      [] {
        ParseSceneSpec(kMinimal, "mini.yaml", {{"scene.tower.panels", "0"}});
      },
      {"tower.panels"});
}

// `n` copies of `item` as a YAML flow list.
std::string FlowList(int n, const std::string& item) {
  std::string list = "[";
  for (int i = 0; i < n; ++i) list += (i ? ", " : "") + item;
  return list + "]";
}

TEST(SceneSpec, ListsAreBoundedWhenRead) {
  const std::string stands =
      std::string(kMinimal) + "stands: " + FlowList(1001, "{name: s}");
  ExpectInputError([&] { ParseSceneSpec(stands, "s.yaml"); },
                   {"s.yaml:6", "field 'stands'", "1001 entries; at most 1000"});
  const std::string arms = "tower:\n  body_height_m: 2.0\n  crossarms: " +
                           FlowList(17, "{height_m: 1.8, span_m: 0.9}") + "\n";
  ExpectInputError([&] { ParseSceneSpec(arms, "a.yaml"); },
                   {"a.yaml:3", "tower.crossarms", "at most 16"});
  const std::string models =
      std::string(kMinimal) + "models: " + FlowList(257, "{path: m.glb}");
  ExpectInputError([&] { ParseSceneSpec(models, "m.yaml"); },
                   {"field 'models'", "257 entries; at most 256"});
  EXPECT_EQ(
      ParseSceneSpec(std::string(kMinimal) + "stands: " + FlowList(1000, "{name: s}"),
                     "s.yaml")
          .stands.size(),
      1000u);
}

TEST(SceneBuilder, StandsBeyondTheTriangleBudgetAreRefusedBeforeTheyAreBuilt) {
  // 1000 stands of 40 discs: some 45 million triangles (GiBs) before.
  SceneSpec spec = ParseSceneSpec(kMinimal, "many.yaml");
  spec.tower.insulator.discs = 40;
  spec.stands.resize(1000);
  ExpectInputError(
      [&] { BuildScene(spec, 1); },
      {"many.yaml", "field 'stands'", "1000 stands of", "past 10000000 triangles"});
  spec.stands.resize(10);
  EXPECT_GT(BuildScene(spec, 1).TriangleCount(), 10u * 10'000);
}

TEST(SceneFiles, AllBuiltInScenesParseAndBuild) {
  for (const char* path : {"scenes/miniature_t_tower.yaml", "scenes/tower_35kv_t.yaml",
                           "scenes/double_circuit.yaml"}) {
    const SceneSpec spec = LoadSceneSpec(path);
    const Scene scene = BuildScene(spec, 3);
    EXPECT_GT(scene.TriangleCount(), 1000u) << path;
    int insulators = 0;
    for (const Component& c : scene.components)
      insulators += c.object_class == ObjectClass::kInsulator;
    const int expected = spec.tower.type == "double_circuit"
                             ? 6
                             : 3 + static_cast<int>(spec.stands.size());
    EXPECT_EQ(insulators, expected) << path;
  }
}

TEST(SceneBuilder, DefaultSceneHasSevenHangingStringsWhereSpecified) {
  const SceneSpec spec = LoadSceneSpec("scenes/miniature_t_tower.yaml");
  const Scene scene = BuildScene(spec, 1);
  for (const Component& c : scene.components) {
    if (c.object_class != ObjectClass::kInsulator) continue;
    // Strings hang vertically: axis up, length near discs * pitch.
    EXPECT_GT(c.axis.z(), 0.99) << c.name;
    EXPECT_NEAR(c.length_m, spec.tower.insulator.discs * spec.tower.insulator.pitch_m,
                0.08)
        << c.name;
    EXPECT_GT(c.centroid_enu.z(), 0.5) << c.name;
  }
  // The left crossarm string hangs under the left tip at x = -span.
  bool found = false;
  for (const Component& c : scene.components) {
    if (c.name == "insulator_0") {
      found = true;
      EXPECT_NEAR(c.centroid_enu.x(), -spec.tower.crossarms[0].span_m, 1e-3);
      EXPECT_NEAR(c.centroid_enu.y(), 0.0, 1e-3);
      EXPECT_LT(c.centroid_enu.z(), spec.tower.crossarms[0].height_m);
    }
  }
  EXPECT_TRUE(found);
}

TEST(SceneBuilder, SameSeedSameScene) {
  const SceneSpec spec = LoadSceneSpec("scenes/miniature_t_tower.yaml");
  const Scene a = BuildScene(spec, 5), b = BuildScene(spec, 5), c = BuildScene(spec, 6);
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    ASSERT_EQ(a.meshes[i].positions, b.meshes[i].positions);
  }
  EXPECT_EQ(a.textures[0].srgb, b.textures[0].srgb);
  EXPECT_NE(a.textures[0].srgb, c.textures[0].srgb);
}

TEST(SceneBuilder, HeadingRotatesTheTower) {
  SceneSpec spec = ParseSceneSpec(kMinimal, "mini.yaml");
  spec.anchor.heading_deg = 0.0;  // crossarm along north
  const Scene scene = BuildScene(spec, 1);
  for (const Component& c : scene.components) {
    if (c.name == "insulator_0") {
      EXPECT_NEAR(c.centroid_enu.x(), 0.0, 1e-3);
      EXPECT_NEAR(std::abs(c.centroid_enu.y()), 0.9, 1e-3);
    }
  }
}

}  // namespace
}  // namespace ptisim::sim
