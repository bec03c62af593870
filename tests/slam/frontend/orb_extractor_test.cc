#include "slam/frontend/orb_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <set>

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
