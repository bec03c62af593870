// MPA and mIoU against confusion matrices computed by hand.

#include <cmath>

#include <gtest/gtest.h>

#include "sim/scene/scene.h"
#include "sim/segmenter/segmentation_metrics.h"

namespace ptisim::sim {
namespace {

// A 4 x 4 mask from a row-major list of 0/1 values.
cv::Mat Mask(std::initializer_list<uint8_t> v) {
  cv::Mat m(4, 4, CV_8UC1);
  std::copy(v.begin(), v.end(), m.begin<uint8_t>());
  return m;
}

TEST(SegmentationMetrics, MatchesAHandComputedConfusionMatrix) {
  const cv::Mat truth = Mask({1, 1, 0, 0,  //
                              1, 1, 0, 0,  //
                              0, 0, 0, 0,  //
                              0, 0, 0, 0});
  const cv::Mat pred = Mask({1, 1, 1, 0,  //
                             1, 0, 0, 0,  //
                             0, 0, 0, 1,  //
                             0, 0, 0, 0});
  const SegmentationMetrics m = Evaluate(pred, truth);
  EXPECT_EQ(m.true_positive, 3);
  EXPECT_EQ(m.false_positive, 2);
  EXPECT_EQ(m.false_negative, 1);
  EXPECT_EQ(m.true_negative, 10);
  // Per class: insulator acc 3/4, IoU 3/6; background acc 10/12, IoU 10/13.
  EXPECT_DOUBLE_EQ(m.InsulatorAccuracy(), 0.75);
  EXPECT_DOUBLE_EQ(m.BackgroundAccuracy(), 10.0 / 12.0);
  EXPECT_DOUBLE_EQ(m.InsulatorIoU(), 0.5);
  EXPECT_DOUBLE_EQ(m.BackgroundIoU(), 10.0 / 13.0);
  EXPECT_DOUBLE_EQ(m.MPA(), (0.75 + 10.0 / 12.0) / 2);
  EXPECT_DOUBLE_EQ(m.MIoU(), (0.5 + 10.0 / 13.0) / 2);
}

TEST(SegmentationMetrics, AccumulatesCountsOverFrames) {
  const cv::Mat truth = Mask({1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  const cv::Mat all = Mask({1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1});
  const cv::Mat none = cv::Mat::zeros(4, 4, CV_8UC1);
  SegmentationMetrics m = Evaluate(all, truth);  // TP 4, FP 12
  m += Evaluate(none, truth);                    // FN 4, TN 12
  EXPECT_EQ(m.Total(), 32);
  EXPECT_EQ(m.true_positive, 4);
  EXPECT_EQ(m.false_positive, 12);
  EXPECT_EQ(m.false_negative, 4);
  EXPECT_EQ(m.true_negative, 12);
  // Dataset-level, not a mean of per-frame scores: acc 4/8 and 12/24.
  EXPECT_DOUBLE_EQ(m.MPA(), 0.5);
  EXPECT_DOUBLE_EQ(m.MIoU(), (4.0 / 20.0 + 12.0 / 28.0) / 2);
  SegmentationMetrics n;
  n.Accumulate(all, truth);
  n.Accumulate(none, truth);
  EXPECT_EQ(n.true_negative, m.true_negative);
  EXPECT_EQ(n.false_positive, m.false_positive);
}

TEST(SegmentationMetrics, AbsentClassesAreLeftOutOfTheMeans) {
  const cv::Mat none = cv::Mat::zeros(4, 4, CV_8UC1);
  const SegmentationMetrics m = Evaluate(none, none);
  EXPECT_TRUE(std::isnan(m.InsulatorAccuracy()));
  EXPECT_TRUE(std::isnan(m.InsulatorIoU()));
  EXPECT_DOUBLE_EQ(m.MPA(), 1.0);
  EXPECT_DOUBLE_EQ(m.MIoU(), 1.0);
  EXPECT_TRUE(std::isnan(SegmentationMetrics{}.MPA()));
}

TEST(SegmentationMetrics, NonzeroMeansInsulatorAndTruthComesFromTheClassLayer) {
  cv::Mat cls = cv::Mat::zeros(4, 4, CV_8UC1);
  cls.at<uint8_t>(0, 0) = static_cast<uint8_t>(ObjectClass::kInsulator);
  cls.at<uint8_t>(0, 1) = static_cast<uint8_t>(ObjectClass::kFitting);
  const cv::Mat truth = InsulatorTruth(cls);
  EXPECT_EQ(cv::countNonZero(truth), 1);
  EXPECT_EQ(truth.at<uint8_t>(0, 0), 1);
  cv::Mat pred = cv::Mat::zeros(4, 4, CV_8UC1);
  pred.at<uint8_t>(0, 0) = 255;
  EXPECT_EQ(Evaluate(pred, truth).true_positive, 1);
  EXPECT_DOUBLE_EQ(Evaluate(pred, truth).MIoU(), 1.0);
}

}  // namespace
}  // namespace ptisim::sim
