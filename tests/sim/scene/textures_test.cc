#include "sim/scene/textures.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace ptisim::sim {
namespace {

constexpr uint64_t kSeed = 7;

// Each kind's default size in texels.
const std::map<std::string, int> kDefaultSizes = {
    {"gravel", 1024}, {"roof_membrane", 1024}, {"concrete", 512},         {"brick", 512},
    {"facade", 1024}, {"grass", 1024},         {"galvanised_steel", 256}, {"glaze", 256}};

// The kinds a feature-based SLAM must track on (the rest are near-white multipliers).
const std::vector<std::string> kTrackedKinds = {"gravel", "brick", "concrete",
                                                "facade", "grass", "roof_membrane"};

// Textures built once with kSeed and shared by the tests.
const Texture& Built(const std::string& name) {
  static std::map<std::string, Texture> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, MakeTextureByName(name, kSeed)).first;
  return it->second;
}

// Luma (0..255) of texel (x, y).
double Grey(const Texture& t, int x, int y) {
  const uint8_t* p = &t.srgb[(static_cast<size_t>(y) * t.width + x) * 3];
  return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

// Mean absolute luma difference between columns a and b (rows when `rows`).
double LineDifference(const Texture& t, int a, int b, bool rows) {
  const int n = rows ? t.width : t.height;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    sum += rows ? std::abs(Grey(t, i, a) - Grey(t, i, b))
                : std::abs(Grey(t, a, i) - Grey(t, b, i));
  }
  return sum / n;
}

// What the camera sees of a textured surface a few metres away: the texture
// repeated over 1280 x 960 texels (from an arbitrary offset), box-filtered
// down by two to 640 x 480, in grey.
cv::Mat DistantView(const Texture& t) {
  cv::Mat tiled(960, 1280, CV_8UC3);
  for (int y = 0; y < tiled.rows; ++y) {
    for (int x = 0; x < tiled.cols; ++x) {
      const uint8_t* p = &t.srgb[((static_cast<size_t>(y + 37) % t.height) * t.width +
                                  (x + 91) % t.width) *
                                 3];
      tiled.at<cv::Vec3b>(y, x) = cv::Vec3b(p[0], p[1], p[2]);
    }
  }
  cv::Mat small, grey;
  cv::resize(tiled, small, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

struct OrbStats {
  int keypoints = 0;
  int cells = 0;  // of the 8 x 6 grid's 48 cells, those holding a keypoint
};

// Plain OpenCV ORB as the acceptance test runs it.
OrbStats RunOrb(const cv::Mat& grey) {
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(1500, 1.2f, 8)->detect(grey, keypoints);
  bool hit[6][8] = {};
  for (const cv::KeyPoint& kp : keypoints) {
    const int cx = std::min(7, static_cast<int>(kp.pt.x * 8 / grey.cols));
    const int cy = std::min(5, static_cast<int>(kp.pt.y * 6 / grey.rows));
    hit[cy][cx] = true;
  }
  OrbStats stats;
  stats.keypoints = static_cast<int>(keypoints.size());
  for (const auto& row : hit) {
    for (bool h : row) stats.cells += h;
  }
  return stats;
}

TEST(Textures, SameSeedGivesIdenticalBytes) {
  for (const std::string& name : TextureNames()) {
    EXPECT_EQ(MakeTextureByName(name, kSeed).srgb, Built(name).srgb) << name;
  }
}

TEST(Textures, DifferentSeedsGiveDifferentTextures) {
  for (const std::string& name : TextureNames()) {
    EXPECT_NE(MakeTextureByName(name, kSeed + 1).srgb, Built(name).srgb) << name;
  }
}

TEST(Textures, EveryNameBuildsWithItsSizeAndFullMipChain) {
  ASSERT_EQ(TextureNames().size(), kDefaultSizes.size());
  for (const std::string& name : TextureNames()) {
    ASSERT_EQ(kDefaultSizes.count(name), 1u) << name;
    const Texture& t = Built(name);
    const int size = kDefaultSizes.at(name);
    EXPECT_EQ(t.name, name);
    EXPECT_EQ(t.width, size) << name;
    EXPECT_EQ(t.height, size) << name;
    EXPECT_EQ(t.srgb.size(), static_cast<size_t>(size) * size * 3) << name;
    int levels = 1;
    while ((1 << (levels - 1)) < size) ++levels;
    ASSERT_EQ(static_cast<int>(t.mips.size()), levels) << name;
    EXPECT_EQ(t.mips.back().width, 1) << name;
    EXPECT_EQ(t.mips.back().height, 1) << name;
  }
}

TEST(Textures, HonoursRequestedSize) {
  EXPECT_EQ(MakeGravelTexture(kSeed, 256).width, 256);
  EXPECT_EQ(MakeFacadeTexture(kSeed, 512).height, 512);
  EXPECT_EQ(MakeBrickTexture(kSeed, 1024).width, 1024);
  EXPECT_EQ(MakeGlazeTexture(kSeed, 64).mips.size(), 7u);
}

TEST(Textures, TilesWithoutSeam) {
  for (const std::string& name : TextureNames()) {
    const Texture& t = Built(name);
    for (bool rows : {false, true}) {
      const int n = rows ? t.height : t.width;
      double interior = 0.0;
      for (int i = 0; i + 1 < n; ++i) interior += LineDifference(t, i, i + 1, rows);
      interior /= n - 1;
      const double seam = LineDifference(t, n - 1, 0, rows);
      std::printf("%-16s %s seam %5.2f, interior neighbours %5.2f\n", name.c_str(),
                  rows ? "rows   " : "columns", seam, interior);
      EXPECT_LE(seam, 1.5 * interior + 1.0) << name << (rows ? " rows" : " columns");
    }
  }
}

TEST(Textures, SeamCheckWouldCatchUnrelatedEdges) {
  // Columns half a tile apart are unrelated: were they the tile's edges, the
  // check above would flag the seam.
  for (const std::string name : {"gravel", "grass"}) {
    const Texture& t = Built(name);
    double interior = 0.0;
    for (int i = 0; i + 1 < t.width; ++i) interior += LineDifference(t, i, i + 1, false);
    interior /= t.width - 1;
    EXPECT_GT(LineDifference(t, t.width / 2, 0, false), 1.5 * interior + 1.0) << name;
  }
}

TEST(Textures, OrbFindsManyWellSpreadCornersAtADistance) {
  for (const std::string& name : kTrackedKinds) {
    const OrbStats stats = RunOrb(DistantView(Built(name)));
    std::printf("%-14s ORB keypoints %4d, grid cells %2d / 48\n", name.c_str(),
                stats.keypoints, stats.cells);
    EXPECT_GE(stats.keypoints, 1000) << name;
    EXPECT_GE(stats.cells, 40) << name;
  }
}

TEST(Textures, MultipliersStayNearWhite) {
  for (const std::string name : {"galvanised_steel", "glaze"}) {
    const Texture& t = Built(name);
    double sum = 0.0;
    for (int y = 0; y < t.height; ++y) {
      for (int x = 0; x < t.width; ++x) sum += Grey(t, x, y);
    }
    const double mean = sum / (static_cast<double>(t.width) * t.height);
    std::printf("%-16s mean grey %.1f\n", name.c_str(), mean);
    EXPECT_GT(mean, 200.0) << name;
  }
}

TEST(Textures, ReportsGenerationTime) {
  double total_ms = 0.0;
  for (const std::string& name : TextureNames()) {
    const auto start = std::chrono::steady_clock::now();
    const Texture t = MakeTextureByName(name, kSeed + 2);
    const double ms = std::chrono::duration<double, std::milli>(
                          std::chrono::steady_clock::now() - start)
                          .count();
    total_ms += ms;
    std::printf("%-16s %4d^2 generated in %6.1f ms\n", name.c_str(), t.width, ms);
  }
  std::printf("all eight textures: %.1f ms\n", total_ms);
}

TEST(Textures, UnknownNameThrowsListingValidNames) {
  try {
    MakeTextureByName("marble", kSeed);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("marble"), std::string::npos) << what;
    for (const std::string& name : TextureNames()) {
      EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace ptisim::sim
