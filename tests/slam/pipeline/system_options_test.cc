#include "slam/pipeline/system_options_io.h"

#include <cstdio>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "slam/core/field_docs.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {
namespace {

// "a.b.c" -> "c".
std::string SplitLast(const std::string& path) {
  return path.substr(path.rfind('.') + 1);
}

// The node at a dotted path of `doc` (undefined when absent).
YAML::Node At(YAML::Node doc, const std::string& path) {
  std::vector<YAML::Node> chain{doc};
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    chain.push_back(chain.back()[path.substr(start, dot - start)]);
    if (dot == std::string::npos) return chain.back();
    start = dot + 1;
  }
}

TEST(SystemOptionsFile, TheShippedFileHoldsExactlyTheBuiltInDefaults) {
  // scenes/slam/pti_slam.yaml is generated from the reader (the CLI test
  // keeps it current); here: every field the reader declares is in it with
  // the reader's default, and nothing else is (the reader reads all of it).
  const std::string path = "scenes/slam/pti_slam.yaml";  // tests run in the source folder
  const YAML::Node doc = YAML::Load(ReadTextFile(path));
  const FieldLog fields = DescribeSystemOptions();
  ASSERT_GT(fields.size(), 60u);
  for (const FieldRecord& f : fields) {
    const YAML::Node node = At(doc, f.path);
    ASSERT_TRUE(node.IsDefined()) << f.path << " missing from " << path;
    if (f.type != "mapping") {
      EXPECT_EQ(node.Scalar(), f.default_value) << f.path;
    }
    EXPECT_FALSE(f.meaning.empty()) << f.path << " has no meaning for the reference";
  }
  EXPECT_NO_THROW(LoadSystemOptions(path, {}));
}

TEST(SystemOptionsFile, ReadingTheDefaultsTextGivesTheDefaultOptions) {
  const SystemOptions built_in = LoadSystemOptions("", {});
  const std::string text = CommentedDefaults(DescribeSystemOptions(), "defaults");
  const SystemOptions read = ReadSystemOptions(YamlMap::Parse(text, "defaults.yaml"));
  EXPECT_EQ(read.tracker.orb.num_features, built_in.tracker.orb.num_features);
  EXPECT_EQ(read.tracker.two_view.min_parallax_deg, built_in.tracker.two_view.min_parallax_deg);
  EXPECT_EQ(read.semantic.depth.final_sigma_x_depth,
            built_in.semantic.depth.final_sigma_x_depth);
  EXPECT_EQ(read.semantic.objects.depth_sigma_ratio, built_in.semantic.objects.depth_sigma_ratio);
  EXPECT_EQ(read.semantic.gnss_prior.max_offset_sigmas,
            built_in.semantic.gnss_prior.max_offset_sigmas);
  EXPECT_EQ(read.tracker.new_map_after_lost_s, built_in.tracker.new_map_after_lost_s);
  EXPECT_EQ(read.atlas_min_keyframes, built_in.atlas_min_keyframes);
  EXPECT_EQ(read.mode, built_in.mode);
}

TEST(SystemOptionsFile, EveryValueTheReaderAcceptsPassesTheOptionsCheck) {
  // The reader's ranges are the user's; SystemOptions::Check() holds what
  // the algorithms need. Every edge of every declared range is either
  // refused when read (naming the field) or passes Check(): never accepted
  // and then aborted on (the fuzz findings fixed in the reader were such).
  int tried = 0, refused = 0;
  for (const FieldRecord& f : DescribeSystemOptions()) {
    for (const std::string& value : EdgeValues(f)) {
      ++tried;
      try {
        const SystemOptions o = LoadSystemOptions("", {{"slam." + f.path, value}});
        EXPECT_TRUE(o.Check()) << f.path << " = " << value << " read, but fails Check()";
      } catch (const InputError& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find(SplitLast(f.path)), std::string::npos)
            << e.what();
      }
    }
  }
  EXPECT_GT(tried, 120);
  std::printf("%d edge values of the declared ranges: %d read and checked, %d refused\n",
              tried, tried - refused, refused);
}

}  // namespace
}  // namespace ptisim::slam
