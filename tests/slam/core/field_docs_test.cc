#include "slam/core/field_docs.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace ptisim::slam {
namespace {

// A reader of a small file kind, as the real ones are written.
struct Settings {
  double radius_m = 2.5;
  int count = 3;
  double tilt_deg = 0.0;
  bool enabled = true;
  std::string material = "glass";
  std::vector<double> heights_m;
};

Settings ReadSettings(const YamlMap& root) {
  Settings s;
  s.radius_m = root.Number("radius_m", s.radius_m, 0.1, 100.0, "orbit radius");
  s.count = root.Int("count", s.count, 1, 10, "how many");
  s.tilt_deg = root.Number("tilt_deg", s.tilt_deg, -5.0, 5.0, {"lean", "the base's"});
  const YamlMap inner = root.MapOrEmpty("inner", "a nested block");
  s.enabled = inner.Bool("enabled", s.enabled, "switch");
  s.material = inner.Choice("material", s.material, {"ceramic", "glass"}, "disc material");
  inner.Finish();
  for (const YamlMap& item : root.MapList("items", "one per string")) {
    s.heights_m.push_back(item.Number("height_m", 0.0, 50.0, {"above the base", nullptr}));
    item.Finish();
  }
  root.Finish();
  return s;
}

FieldLog Describe(const std::string& text) {
  auto log = std::make_shared<FieldLog>();
  ReadSettings(YamlMap::Describe(text, "settings.yaml", log));
  return *log;
}

const FieldRecord& Find(const FieldLog& log, const std::string& path) {
  for (const FieldRecord& r : log) {
    if (r.path == path) return r;
  }
  ADD_FAILURE() << path << " not recorded";
  static const FieldRecord kNone;
  return kNone;
}

TEST(FieldLog, RecordsEachFieldOnceWithItsDefaultRangeAndMeaning) {
  // Two list items, so the item fields are read twice: recorded once.
  const FieldLog log = Describe("items: [{height_m: 1}, {height_m: 2}]\nradius_m: 7\n");
  ASSERT_EQ(log.size(), 8u);
  const FieldRecord& radius = Find(log, "radius_m");
  EXPECT_EQ(radius.type, "number");
  EXPECT_EQ(radius.default_value, "2.5");  // the reader's fallback, not the file's 7
  EXPECT_EQ(radius.range, "[0.1, 100]");
  EXPECT_EQ(radius.meaning, "orbit radius");
  EXPECT_FALSE(radius.required);
  EXPECT_EQ(Find(log, "count").range, "[1, 10]");
  EXPECT_EQ(Find(log, "inner").type, "mapping");
  EXPECT_EQ(Find(log, "inner.material").range, "ceramic | glass");
  const FieldRecord& height = Find(log, "items[].height_m");
  EXPECT_TRUE(height.required);
  EXPECT_EQ(height.meaning, "above the base");
}

TEST(FieldLog, NothingIsRecordedWithoutALog) {
  // Parse (no log) reads as before; Describe changes nothing of what is read.
  const Settings plain = ReadSettings(YamlMap::Parse("radius_m: 7\n", "settings.yaml"));
  auto log = std::make_shared<FieldLog>();
  const Settings described =
      ReadSettings(YamlMap::Describe("radius_m: 7\n", "settings.yaml", log));
  EXPECT_EQ(plain.radius_m, 7.0);
  EXPECT_EQ(described.radius_m, 7.0);
  EXPECT_FALSE(log->empty());
}

TEST(FieldDocs, CommentedDefaultsReadBackAsTheDefaults) {
  FieldLog log = Describe("");
  const std::string text = CommentedDefaults(log, "Header text.", 60);
  EXPECT_EQ(text.rfind("# Header text.\n", 0), 0u) << text;
  const YAML::Node doc = YAML::Load(text);
  EXPECT_EQ(doc["radius_m"].as<std::string>(), "2.5");
  EXPECT_EQ(doc["count"].as<int>(), 3);
  EXPECT_TRUE(doc["inner"]["enabled"].as<bool>());
  EXPECT_EQ(doc["inner"]["material"].as<std::string>(), "glass");
  // A default in words has no value: the field is named in a comment only.
  EXPECT_FALSE(doc["tilt_deg"].IsDefined());
  EXPECT_NE(text.find("# tilt_deg:"), std::string::npos) << text;
  EXPECT_NE(text.find("(default: the base's)"), std::string::npos) << text;
  // And the reader takes the file as it is.
  const Settings s = ReadSettings(YamlMap::Parse(text, "defaults.yaml"));
  EXPECT_EQ(s.radius_m, 2.5);
  EXPECT_EQ(s.material, "glass");
  // Every line fits the width but for a word too long to break.
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) EXPECT_LE(line.size(), 60u) << line;
}

TEST(FieldDocs, TheTableNamesEveryFieldWithItsPrefixAndUnit) {
  const std::string table = FieldTable(Describe(""), "demo.");
  EXPECT_NE(table.find("| `demo.radius_m` | number | m | `2.5` | [0.1, 100] | orbit radius |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `demo.inner.material` | choice |  | `glass` | ceramic \\| glass |"),
            std::string::npos)
      << table;
  // A default given in words is text, not a value to type.
  EXPECT_NE(table.find("| `demo.tilt_deg` | number | deg | *the base's* | [-5, 5] |"),
            std::string::npos)
      << table;
}

TEST(FieldDocs, EdgeValuesAreTheRangesBoundsChoicesAndBoth) {
  const FieldLog log = Describe("");
  using V = std::vector<std::string>;
  EXPECT_EQ(EdgeValues(Find(log, "radius_m")), (V{"0.1", "100"}));
  EXPECT_EQ(EdgeValues(Find(log, "count")), (V{"1", "10", "2"}));
  EXPECT_EQ(EdgeValues(Find(log, "inner.material")), (V{"ceramic", "glass"}));
  EXPECT_EQ(EdgeValues(Find(log, "inner.enabled")), (V{"true", "false"}));
  EXPECT_TRUE(EdgeValues(Find(log, "inner")).empty());
}

TEST(FieldDocs, UnitsComeFromTheNamesEnding) {
  EXPECT_EQ(UnitOfField("plan.radius_m"), "m");
  EXPECT_EQ(UnitOfField("yaw_rate_dps"), "deg/s");
  EXPECT_EQ(UnitOfField("wind_mps"), "m/s");
  EXPECT_EQ(UnitOfField("a.rate_hz"), "Hz");
  EXPECT_EQ(UnitOfField("tilt_deg"), "deg");
  EXPECT_EQ(UnitOfField("features"), "");
  EXPECT_EQ(UnitOfField("min_baseline_x_depth"), "");
}

}  // namespace
}  // namespace ptisim::slam
