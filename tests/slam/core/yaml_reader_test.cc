#include "slam/core/yaml_reader.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/testing/expect_input_error.h"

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

TEST(YamlMap, AKeyGivenTwiceNamesBothLines) {
  // yaml-cpp keeps both and answers with the first: the second was ignored.
  testing::ExpectInputError([] { YamlMap::Parse("a: 1\nb: 2\na: 3\n", "d.yaml"); },
                            {"d.yaml:3", "'a'", "given twice (first on line 1)"});
  testing::ExpectInputError(
      [] { YamlMap::Parse("top:\n  list:\n    - {x: 1, x: 2}\n", "n.yaml"); },
      {"n.yaml:3", "'x'", "twice"});
  EXPECT_NO_THROW(YamlMap::Parse("a: {x: 1}\nb: {x: 1}\n", "ok.yaml"));
}

TEST(YamlMap, AFieldNameMustBePlainText) {
  // Found by fuzzing: Finish() converted `[a]` to text and threw yaml-cpp's
  // own exception (exit 1 instead of 2).
  for (const char* text : {"[a]: 1\n", "top:\n  {x: 1}: 2\n", "? [a, b]\n: 3\n"}) {
    testing::ExpectInputError([&] { YamlMap::Parse(text, "k.yaml"); },
                              {"k.yaml:", "field name must be plain text"});
  }
}

TEST(YamlMap, LoadRefusesEmptyAndNonRegularFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("ptisim_yaml_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string empty = (dir / "empty.yaml").string();
  std::ofstream(empty) << "# only a comment\n";
  testing::ExpectInputError([&] { YamlMap::Load(empty); }, {"empty.yaml", "no fields"});
  testing::ExpectInputError([&] { YamlMap::Load(dir.string()); }, {"is a folder"});
  testing::ExpectInputError([] { YamlMap::Load("/dev/null"); },
                            {"/dev/null", "not a regular file"});
  // A FIFO would block open() until a writer came.
  const std::string fifo = (dir / "fifo.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  testing::ExpectInputError([&] { YamlMap::Load(fifo); }, {"fifo.yaml", "FIFO"});
  // Parse stays lenient: built-in defaults are parsed from "{}" or "".
  EXPECT_NO_THROW(YamlMap::Parse("", "<defaults>"));
  std::filesystem::remove_all(dir);
}

TEST(YamlMap, ListNumbersAreBounded) {
  // plan.centre: [1e300, 0] aborted inside Embree (a ray from infinity).
  const YamlMap root = YamlMap::Parse("a: [1e300, 0, 0]\nb: [1e6, -1e6]\n", "l.yaml");
  testing::ExpectInputError([&] { root.Vector3("a"); }, {"l.yaml:1", "'a'", "outside"});
  EXPECT_EQ(root.Numbers("b"), (std::vector<double>{1e6, -1e6}));
}

TEST(CheckOverridePrefixes, RefusesKeysNoLoaderReads) {
  const std::vector<std::string> prefixes = {"scene.", "plan."};
  EXPECT_NO_THROW(CheckOverridePrefixes(
      {ParseOverride("scene.tower.panels=3"), ParseOverride("plan.laps=2")}, prefixes));
  for (const char* key : {"bogus.key=1", "Scene.tower.x=3", "segmenter.x=1", "scene.=1",
                          "plan=1", "slam.orb.features=9"}) {
    testing::ExpectInputError(
        [&] { CheckOverridePrefixes({ParseOverride(key)}, prefixes); },
        {"--set", "scene., plan."});
  }
}

}  // namespace
}  // namespace ptisim::slam
