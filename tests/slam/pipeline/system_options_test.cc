#include "slam/pipeline/system_options_io.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "slam/core/field_docs.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {
namespace {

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

}  // namespace
}  // namespace ptisim::slam
