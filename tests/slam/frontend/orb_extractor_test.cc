#include "slam/frontend/orb_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <set>

#include "slam/frontend/orb_matcher.h"

namespace ptisim::slam {
namespace {

// Blurred noise: corners everywhere, at every scale.
cv::Mat TexturedImage(int width, int height, uint64_t seed) {
  cv::Mat image(height, width, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.5);
  cv::normalize(image, image, 0, 255, cv::NORM_MINMAX);
  return image;
}

TEST(OrbExtractor, ExtractsTheRequestedNumberOverAllLevels) {
  const OrbExtractor extractor(OrbExtractor::Options{});
  const OrbFeatures features = extractor.Extract(TexturedImage(640, 480, 1));
  EXPECT_EQ(features.keypoints.size(), 1500u);
  EXPECT_EQ(features.descriptors.rows, 1500);
  EXPECT_EQ(features.descriptors.cols, 32);
  std::set<int> levels;
  for (const cv::KeyPoint& kp : features.keypoints) {
    levels.insert(kp.octave);
    EXPECT_GE(kp.pt.x, 0.0f);
    EXPECT_LT(kp.pt.x, 640.0f);
    EXPECT_NEAR(kp.size, 31.0 * extractor.LevelScale(kp.octave), 1e-3);
  }
  EXPECT_EQ(levels.size(), 8u);
}

TEST(OrbExtractor, CellsScaleWithTheImageWidth) {
  const OrbExtractor::Options options;
  EXPECT_EQ(options.CellPx(640), 30);
  EXPECT_EQ(options.CellPx(800), 38);
  EXPECT_EQ(options.CellPx(1024), 48);
  EXPECT_EQ(options.CellPx(320), 30);  // narrower images keep the 640 px cell
}

// Two images of the same texture statistics, 640x480 and 1280x960, the
// right half of each at low contrast. Cells scaled with the width keep the
// share of features there closer to the 640 px one than fixed 30 px cells do
// (measured: 0.214 at 640 px; 0.309 at 1280 px, 0.393 with fixed cells; the
// finer texture relative to the image accounts for the rest).
TEST(OrbExtractor, SpreadsFeaturesAlikeAtEveryImageSize) {
  const auto right_share = [](int width, int cell_px_at_640) {
    cv::Mat image = TexturedImage(width, width * 3 / 4, 4);
    cv::Mat right = image(cv::Rect(width / 2, 0, width / 2, image.rows));
    right.convertTo(right, CV_8U, 0.12, 100);
    OrbExtractor::Options options;
    options.cell_px_at_640 = cell_px_at_640;
    const OrbFeatures f = OrbExtractor(options).Extract(image);
    int count = 0;
    for (const cv::KeyPoint& kp : f.keypoints) count += kp.pt.x >= width / 2 ? 1 : 0;
    return static_cast<double>(count) / static_cast<double>(f.keypoints.size());
  };
  const double small_share = right_share(640, 30);
  const double large_share = right_share(1280, 30);
  const double fixed_share = right_share(1280, 15);  // 30 px cells at 1280 px
  std::printf("low-contrast share: 640 px %.3f, 1280 px %.3f, 1280 px fixed cells %.3f\n",
              small_share, large_share, fixed_share);
  EXPECT_GT(small_share, 0.2);
  EXPECT_LT(std::abs(large_share - small_share),
            0.75 * std::abs(fixed_share - small_share));
}

TEST(OrbMatcher, DescriptorDistanceIsOpenCvsHammingNorm) {
  // Real descriptors, every pair of the first 60 rows of two images: the row
  // overload reads the matrices in place, the Mat overload takes single rows;
  // both must count the differing bits as OpenCV does.
  const OrbExtractor extractor(OrbExtractor::Options{});
  const cv::Mat a = extractor.Extract(TexturedImage(320, 240, 2)).descriptors;
  const cv::Mat b = extractor.Extract(TexturedImage(320, 240, 3)).descriptors;
  ASSERT_GE(a.rows, 60);
  ASSERT_GE(b.rows, 60);
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      const int expected =
          static_cast<int>(cv::norm(a.row(i), b.row(j), cv::NORM_HAMMING));
      EXPECT_EQ(DescriptorDistance(a, i, b, j), expected) << i << " " << j;
      EXPECT_EQ(DescriptorDistance(a.row(i), b.row(j)), expected) << i << " " << j;
    }
    EXPECT_EQ(DescriptorDistance(a, i, a, i), 0);
  }
  cv::Mat inverted;
  cv::bitwise_not(a.row(0), inverted);
  EXPECT_EQ(DescriptorDistance(a.row(0), inverted), 256);
}

TEST(OrbExtractor, SpreadsFeaturesUniformly) {
  // Strong texture only in the left half and weak texture on the right: the
  // right half must still get a fair share (weak corners accepted there).
  cv::Mat image = TexturedImage(640, 480, 2);
  cv::Mat right = image(cv::Rect(320, 0, 320, 480));
  right.convertTo(right, CV_8U, 0.12, 100);
  const OrbFeatures features = OrbExtractor(OrbExtractor::Options{}).Extract(image);
  int level0_left = 0, level0_right = 0;
  for (const cv::KeyPoint& kp : features.keypoints) {
    if (kp.octave != 0) continue;
    (kp.pt.x < 320 ? level0_left : level0_right)++;
  }
  EXPECT_GT(level0_right, level0_left / 2) << level0_left << " vs " << level0_right;
}

TEST(OrbExtractor, CellsWithoutStrongCornersKeepTheirBestWeakOne) {
  // The low-threshold retry runs per cell; it must pick what a low-threshold
  // FAST pass over the whole level would have found best in that cell.
  cv::Mat image = TexturedImage(640, 480, 4);
  cv::Mat right = image(cv::Rect(320, 0, 320, 480));
  right.convertTo(right, CV_8U, 0.12, 100);
  const OrbExtractor::Options options;
  const OrbFeatures features = OrbExtractor(options).Extract(image);

  constexpr int kBorder = 19;  // the extractor's edge threshold
  const cv::Rect inner(kBorder, kBorder, 640 - 2 * kBorder, 480 - 2 * kBorder);
  std::vector<cv::KeyPoint> low;
  cv::FAST(image(inner), low, options.min_fast_threshold, true);
  const auto cell_of = [&](cv::Point2f pt) {
    return static_cast<int>(pt.y) / options.CellPx(640) * 1000 +
           static_cast<int>(pt.x) / options.CellPx(640);
  };
  int weak_picks = 0;
  for (const cv::KeyPoint& kp : features.keypoints) {
    if (kp.octave != 0 || kp.response >= options.fast_threshold) continue;
    ++weak_picks;
    const cv::KeyPoint* best = nullptr;
    for (const cv::KeyPoint& c : low) {
      const cv::Point2f pt(c.pt.x + kBorder, c.pt.y + kBorder);
      if (cell_of(pt) != cell_of(kp.pt)) continue;
      EXPECT_LT(c.response, options.fast_threshold)
          << "a weak pick in a cell with a strong corner";
      if (best == nullptr || c.response > best->response) best = &c;
    }
    ASSERT_NE(best, nullptr);
    EXPECT_EQ(best->response, kp.response);
  }
  EXPECT_GT(weak_picks, 20);
}

TEST(OrbExtractor, IsDeterministicAndRotationInvariant) {
  const OrbExtractor extractor(OrbExtractor::Options{});
  const cv::Mat image = TexturedImage(640, 480, 3);
  const OrbFeatures a = extractor.Extract(image);
  const OrbFeatures b = extractor.Extract(image);
  ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING), 0.0);

  // A 90-degree rotation maps corners onto corners: descriptors of the same
  // physical corner must stay close (orientation compensated).
  cv::Mat rotated;
  cv::rotate(image, rotated, cv::ROTATE_90_CLOCKWISE);
  const OrbFeatures r = extractor.Extract(rotated);
  int matched = 0, close = 0;
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    if (a.keypoints[i].octave != 0) continue;
    // (x, y) -> (H - 1 - y, x) under ROTATE_90_CLOCKWISE.
    const cv::Point2f expected(479.0f - a.keypoints[i].pt.y, a.keypoints[i].pt.x);
    for (size_t j = 0; j < r.keypoints.size(); ++j) {
      if (r.keypoints[j].octave != 0 || cv::norm(r.keypoints[j].pt - expected) > 0.5)
        continue;
      ++matched;
      const double distance =
          cv::norm(a.descriptors.row(static_cast<int>(i)),
                   r.descriptors.row(static_cast<int>(j)), cv::NORM_HAMMING);
      if (distance < 50) ++close;
      break;
    }
  }
  ASSERT_GT(matched, 50);
  EXPECT_GT(close, matched * 0.8) << close << " of " << matched;
}

}  // namespace
}  // namespace ptisim::slam
