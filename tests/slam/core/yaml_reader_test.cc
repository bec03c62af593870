#include "slam/core/yaml_reader.h"

#include <gtest/gtest.h>

namespace ptisim::slam {
namespace {

TEST(YamlMap, ReadsTypedFieldsAndRejectsUnread) {
  const YamlMap root =
      YamlMap::Parse("a: 1.5\nb: {c: true, d: [1, 2, 3]}\nname: x\n", "t.yaml");
  EXPECT_DOUBLE_EQ(root.Number("a"), 1.5);
  const YamlMap b = root.Map("b");
  EXPECT_TRUE(b.Bool("c", false));
  EXPECT_EQ(b.Vector3("d"), Eigen::Vector3d(1, 2, 3));
  b.Finish();
  EXPECT_THROW(root.Finish(), InputError);  // "name" never read
  EXPECT_EQ(root.String("name"), "x");
  EXPECT_NO_THROW(root.Finish());
}

TEST(YamlMap, OverrideCreatesAndReplacesNestedFields) {
  // Only keys under the prefix apply, with the prefix stripped.
  const YamlMap root =
      YamlMap::Parse("radius_m: 3\nshape: {laps: 1}\n", "p.yaml",
                     {ParseOverride("plan.radius_m=3.5"),
                      ParseOverride("plan.shape.laps=2"), ParseOverride("scene.x=1")},
                     "plan.");
  EXPECT_DOUBLE_EQ(root.Number("radius_m"), 3.5);
  EXPECT_EQ(root.Map("shape").Int("laps", 0, 0, 10), 2);
  EXPECT_FALSE(root.Has("x"));
  EXPECT_THROW(YamlMap::Parse("radius_m: 3\n", "p.yaml",
                              {ParseOverride("plan.radius_m.deep=1")}, "plan."),
               InputError);
}

TEST(YamlMap, BadOverrideSyntaxIsAnInputError) {
  EXPECT_THROW(ParseOverride("novalue"), InputError);
  EXPECT_THROW(ParseOverride("=3"), InputError);
}

TEST(YamlMap, ErrorNamesFileLineField) {
  const YamlMap root = YamlMap::Parse("x: 1\ny: abc\n", "f.yaml");
  try {
    root.Number("y");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'y'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ptisim::slam
