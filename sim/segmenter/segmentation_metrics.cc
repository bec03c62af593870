#include "sim/segmenter/segmentation_metrics.h"

#include <cmath>
#include <limits>

#include "sim/scene/scene.h"
#include "slam/core/check.h"

namespace ptisim::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Ratio(int64_t num, int64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : kNaN;
}

// Mean of the values that are not NaN; NaN when there are none.
double NanMean(double a, double b) {
  if (std::isnan(a)) return b;
  if (std::isnan(b)) return a;
  return 0.5 * (a + b);
}

}  // namespace

SegmentationMetrics& SegmentationMetrics::operator+=(const SegmentationMetrics& other) {
  true_positive += other.true_positive;
  false_positive += other.false_positive;
  false_negative += other.false_negative;
  true_negative += other.true_negative;
  return *this;
}

void SegmentationMetrics::Accumulate(const cv::Mat& predicted,
                                     const cv::Mat& truth_binary) {
  PTISIM_CHECK(predicted.type() == CV_8UC1 && truth_binary.type() == CV_8UC1 &&
               predicted.size() == truth_binary.size())
      << "metrics need two CV_8UC1 masks of one size";
  int64_t counts[2][2] = {};  // [truth][predicted]
  for (int y = 0; y < predicted.rows; ++y) {
    const uint8_t* p = predicted.ptr<uint8_t>(y);
    const uint8_t* t = truth_binary.ptr<uint8_t>(y);
    for (int x = 0; x < predicted.cols; ++x) ++counts[t[x] != 0][p[x] != 0];
  }
  true_negative += counts[0][0];
  false_positive += counts[0][1];
  false_negative += counts[1][0];
  true_positive += counts[1][1];
}

int64_t SegmentationMetrics::Total() const {
  return true_positive + false_positive + false_negative + true_negative;
}

double SegmentationMetrics::InsulatorAccuracy() const {
  return Ratio(true_positive, true_positive + false_negative);
}

double SegmentationMetrics::BackgroundAccuracy() const {
  return Ratio(true_negative, true_negative + false_positive);
}

double SegmentationMetrics::InsulatorIoU() const {
  return Ratio(true_positive, true_positive + false_positive + false_negative);
}

double SegmentationMetrics::BackgroundIoU() const {
  return Ratio(true_negative, true_negative + false_positive + false_negative);
}

double SegmentationMetrics::MPA() const {
  return NanMean(BackgroundAccuracy(), InsulatorAccuracy());
}

double SegmentationMetrics::MIoU() const {
  return NanMean(BackgroundIoU(), InsulatorIoU());
}

SegmentationMetrics Evaluate(const cv::Mat& predicted, const cv::Mat& truth_binary) {
  SegmentationMetrics m;
  m.Accumulate(predicted, truth_binary);
  return m;
}

cv::Mat InsulatorTruth(const cv::Mat& object_class) {
  PTISIM_CHECK(object_class.type() == CV_8UC1);
  cv::Mat truth = object_class == static_cast<int>(ObjectClass::kInsulator);
  return truth / 255;
}

}  // namespace ptisim::sim
