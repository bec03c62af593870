// The generated reference (docs/configuration.md) lists the fields each sim
// reader records while reading its built-in examples (Describe*). These tests
// check that the examples reach every field users write: each key of the
// shipped scene, plan and lighting files (and of the segmenter fuzz seed that
// sets every field) is in the matching record, and every record has a meaning.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "sim/flight/flight_plan.h"
#include "sim/lighting/lighting.h"
#include "sim/scene/scene_spec.h"
#include "sim/segmenter/segmenter_io.h"
#include "slam/core/field_docs.h"
#include "slam/core/text_file.h"

namespace ptisim::sim {
namespace {

// Every key path of `node`, as the field records write them: dotted from the
// root, the items of a list of mappings as "list[]".
void AddKeyPaths(const YAML::Node& node, const std::string& prefix,
                 std::set<std::string>* paths) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string path =
          prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
      paths->insert(path);
      AddKeyPaths(kv.second, path, paths);
    }
  } else if (node.IsSequence()) {
    for (const YAML::Node& item : node) AddKeyPaths(item, prefix + "[]", paths);
  }
}

std::set<std::string> KeyPathsOf(const std::string& file) {
  std::set<std::string> paths;
  AddKeyPaths(YAML::Load(slam::ReadTextFile(file)), "", &paths);
  return paths;
}

// The YAML files in `folder` (tests run in the source folder).
std::vector<std::string> YamlFilesIn(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::set<std::string> PathsOf(const slam::FieldLog& log) {
  std::set<std::string> paths;
  for (const slam::FieldRecord& r : log) paths.insert(r.path);
  return paths;
}

// Each path recorded once, each with a meaning.
void ExpectWellFormed(const slam::FieldLog& log, const std::string& what) {
  EXPECT_EQ(PathsOf(log).size(), log.size()) << what << " records a path twice";
  for (const slam::FieldRecord& r : log)
    EXPECT_FALSE(r.meaning.empty()) << what << ": " << r.path << " has no meaning";
}

void ExpectCovers(const std::set<std::string>& described, const std::string& file) {
  for (const std::string& key : KeyPathsOf(file))
    EXPECT_EQ(described.count(key), 1u) << file << ": " << key << " is not described";
}

// The position of `path` in `log` (log.size() when absent).
size_t IndexOf(const slam::FieldLog& log, const std::string& path) {
  for (size_t i = 0; i < log.size(); ++i) {
    if (log[i].path == path) return i;
  }
  return log.size();
}

TEST(ReaderFields, SceneRecordsCoverTheShippedScenes) {
  const slam::FieldLog log = DescribeSceneSpec();
  ExpectWellFormed(log, "scene");
  const std::vector<std::string> files = YamlFilesIn("scenes");
  ASSERT_EQ(files.size(), 3u);
  for (const std::string& file : files) ExpectCovers(PathsOf(log), file);
  // The list items reached by the examples.
  for (const char* path :
       {"tower.crossarms[].depth_m", "stands[].yaw_deg", "models[].class"})
    EXPECT_EQ(PathsOf(log).count(path), 1u) << path;
}

TEST(ReaderFields, PlanRecordsCoverTheShippedPlansOfTheirType) {
  const slam::FieldLog common = DescribeFlightPlan("");
  ExpectWellFormed(common, "plan");
  for (const char* path : {"type", "scene", "camera.rate_hz",
                           "perturbations.bursts[].start_s", "perturbations.wind.gust_m"})
    EXPECT_EQ(PathsOf(common).count(path), 1u) << path;
  for (const char* type : {"circumvolant", "checkpoint", "handheld"}) {
    const slam::FieldLog own = DescribeFlightPlan(type);
    ExpectWellFormed(own, type);
    EXPECT_FALSE(own.empty()) << type;
    for (const slam::FieldRecord& r : own)
      EXPECT_EQ(PathsOf(common).count(r.path), 0u)
          << type << ": " << r.path << " is shared";
  }
  const std::vector<std::string> files = YamlFilesIn("flightplans");
  ASSERT_EQ(files.size(), 4u);
  for (const std::string& file : files) {
    const std::string type = YAML::Load(slam::ReadTextFile(file))["type"].Scalar();
    std::set<std::string> described = PathsOf(common);
    for (const std::string& path : PathsOf(DescribeFlightPlan(type)))
      described.insert(path);
    ExpectCovers(described, file);
  }
}

TEST(ReaderFields, PlanBranchesAreListedInReadingOrder) {
  // Fields of other branches, merged from other examples, stand where the
  // reader reads them.
  const slam::FieldLog orbit = DescribeFlightPlan("circumvolant");
  EXPECT_EQ(IndexOf(orbit, "speed_mps") + 1, IndexOf(orbit, "duration_s"));
  EXPECT_EQ(IndexOf(orbit, "gimbal.look_at") + 1, IndexOf(orbit, "gimbal.pitch_deg"));
  const slam::FieldLog checkpoint = DescribeFlightPlan("checkpoint");
  EXPECT_EQ(IndexOf(checkpoint, "points[].position") + 1,
            IndexOf(checkpoint, "points[].look_at"));
  EXPECT_LT(IndexOf(checkpoint, "auto"), IndexOf(checkpoint, "standoff_m"));
  const slam::FieldLog handheld = DescribeFlightPlan("handheld");
  EXPECT_EQ(IndexOf(handheld, "cycles") + 1, IndexOf(handheld, "duration_s"));
  // A field of two types has each type's meaning.
  EXPECT_NE(orbit[IndexOf(orbit, "duration_s")].meaning,
            handheld[IndexOf(handheld, "duration_s")].meaning);
}

TEST(ReaderFields, LightingRecordsCoverTheShippedLightings) {
  const slam::FieldLog log = DescribeLightingOptions();
  ExpectWellFormed(log, "lighting");
  const std::vector<std::string> files = YamlFilesIn("scenes/lighting");
  ASSERT_EQ(files.size(), 4u);
  for (const std::string& file : files) ExpectCovers(PathsOf(log), file);
  // Both ways of giving the sun, in reading order.
  EXPECT_LT(IndexOf(log, "sun.elevation_deg"), IndexOf(log, "sun.date"));
  EXPECT_LT(IndexOf(log, "sun.utc_offset_h"), IndexOf(log, "sun.refraction"));
  EXPECT_LT(IndexOf(log, "light_change.steps[].ramp_s"), log.size());
}

TEST(ReaderFields, SegmenterRecordsCoverEveryField) {
  const slam::FieldLog log = DescribeSegmenterOptions();
  ExpectWellFormed(log, "segmenter");
  ExpectCovers(PathsOf(log), "tests/fuzz/corpus/segmenter/every_field.yaml");
  EXPECT_LT(IndexOf(log, "false_blobs_per_kpx.fitting"),
            IndexOf(log, "false_blob_radius_px"));
}

// Every edge of every declared range (slam::EdgeValues) of a top-level or
// block field (list items need a list) is refused when read or passes the
// options' Check(): never accepted and then aborted on. `read` reads the
// options with one --set override and returns whether they pass Check().
template <typename Read>
void ExpectEdgesReadOrRefused(const slam::FieldLog& log, const std::string& prefix,
                              Read read) {
  int tried = 0, refused = 0;
  for (const slam::FieldRecord& f : log) {
    if (f.path.find("[]") != std::string::npos) continue;
    for (const std::string& value : slam::EdgeValues(f)) {
      ++tried;
      try {
        EXPECT_TRUE(read(slam::YamlOverride{prefix + f.path, value}))
            << f.path << " = " << value << " read, but fails Check()";
      } catch (const slam::InputError&) {
        ++refused;
      }
    }
  }
  EXPECT_GT(tried, 20) << prefix;
  std::printf("%s: %d edge values, %d refused when read\n", prefix.c_str(), tried,
              refused);
}

TEST(ReaderFields, EveryLightingValueTheReaderAcceptsPassesCheck) {
  ExpectEdgesReadOrRefused(DescribeLightingOptions(), "lighting.",
                           [](const slam::YamlOverride& o) {
                             return ParseLightingOptions("", "edges.yaml", {o}).Check();
                           });
}

TEST(ReaderFields, EverySegmenterValueTheReaderAcceptsPassesCheck) {
  ExpectEdgesReadOrRefused(
      DescribeSegmenterOptions(), "segmenter.", [](const slam::YamlOverride& o) {
        return ReadSegmenterOptions(
                   slam::YamlMap::Parse("", "edges.yaml", {o}, "segmenter."))
            .Check();
      });
}

}  // namespace
}  // namespace ptisim::sim
