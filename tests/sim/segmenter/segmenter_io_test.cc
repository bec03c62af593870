// Segmenter options from YAML: a base profile, field overrides, located errors.

#include <string>

#include <gtest/gtest.h>

#include "sim/segmenter/segmenter_io.h"
#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

SimulatedSegmenter::Options Read(const std::string& text,
                                 const std::vector<slam::YamlOverride>& overrides = {}) {
  return ReadSegmenterOptions(
      slam::YamlMap::Parse(text, "segmenter.yaml", overrides, "segmenter."));
}

// The message of the InputError that reading `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    Read(text);
  } catch (const slam::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SegmenterIo, ProfileIsTheBaseAndFieldsOverrideIt) {
  const SimulatedSegmenter::Options paper = SimulatedSegmenter::Profile("segnet-paper");
  const SimulatedSegmenter::Options o = Read(
      "profile: segnet-paper\n"
      "edge_bias_px: -1.25\n"
      "latency_frames: 3\n"
      "false_blobs_per_kpx: {fitting: 2.5}\n");
  EXPECT_EQ(o.edge_bias_px, -1.25);
  EXPECT_EQ(o.latency_frames, 3);
  EXPECT_EQ(o.false_blobs_per_kpx[static_cast<int>(ObjectClass::kFitting)], 2.5);
  EXPECT_EQ(o.false_blobs_per_kpx[static_cast<int>(ObjectClass::kTower)],
            paper.false_blobs_per_kpx[static_cast<int>(ObjectClass::kTower)]);
  EXPECT_EQ(o.edge_noise_px, paper.edge_noise_px);
  EXPECT_EQ(Read("profile: perfect\n").edge_noise_px, 0.0);
  EXPECT_EQ(Read("{}", {{"segmenter.fill_gaps_px", "7"}}).fill_gaps_px, 7);
}

TEST(SegmenterIo, BadInputNamesFileLineAndField) {
  std::string e = ErrorOf("profile: perfect\nedge_noise_px: -1\n");
  EXPECT_NE(e.find("segmenter.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("edge_noise_px"), std::string::npos) << e;
  EXPECT_NE(e.find("2"), std::string::npos) << e;
  e = ErrorOf("profile: segnet\n");
  EXPECT_NE(e.find("segnet-paper"), std::string::npos) << e;
  e = ErrorOf("edge_nosie_px: 1\n");
  EXPECT_NE(e.find("edge_nosie_px"), std::string::npos) << e;
  e = ErrorOf("false_blobs_per_kpx: {steel: 1}\n");
  EXPECT_NE(e.find("steel"), std::string::npos) << e;
}

}  // namespace
}  // namespace ptisim::sim
