#pragma once
// Binary semantic-segmentation scores over the two classes {background,
// insulator}, as the segmentation literature defines them (Long et al.,
// FCN; Badrinarayanan et al., SegNet) on a confusion matrix accumulated over
// all frames of a test set:
//   per-class pixel accuracy  acc_c = n_cc / t_c        (t_c: truth pixels of c)
//   per-class IoU             IoU_c = n_cc / (t_c + p_c - n_cc)  (p_c: predicted)
//   MPA  = mean over classes of acc_c;  mIoU = mean over classes of IoU_c.
// A ratio with a zero denominator (accuracy: the class is absent from the
// truth; IoU: absent from truth and prediction) is NaN and left out of its
// mean (NaN-mean), so an all-background set scores on background alone.

#include <cstdint>

#include <opencv2/core.hpp>

namespace ptisim::sim {

struct SegmentationMetrics {
  int64_t true_positive = 0;   // insulator pixels predicted insulator
  int64_t false_positive = 0;  // background pixels predicted insulator
  int64_t false_negative = 0;  // insulator pixels predicted background
  int64_t true_negative = 0;   // background pixels predicted background

  // Adds another confusion matrix (e.g. the next frame's).
  SegmentationMetrics& operator+=(const SegmentationMetrics& other);
  // Adds one frame: CV_8UC1 masks of the same size, nonzero = insulator.
  void Accumulate(const cv::Mat& predicted, const cv::Mat& truth_binary);

  int64_t Total() const;  // pixels counted
  // Pixel accuracy of the insulator class (recall), NaN without insulator truth.
  double InsulatorAccuracy() const;
  // Pixel accuracy of the background class, NaN without background truth.
  double BackgroundAccuracy() const;
  double InsulatorIoU() const;   // NaN when neither truth nor prediction has insulator
  double BackgroundIoU() const;  // NaN when neither truth nor prediction has background
  double MPA() const;   // mean per-class pixel accuracy in [0, 1], NaN when empty
  double MIoU() const;  // mean per-class IoU in [0, 1], NaN when empty
};

// The confusion matrix of one frame (see Accumulate).
SegmentationMetrics Evaluate(const cv::Mat& predicted, const cv::Mat& truth_binary);

// The exact insulator mask of an object_class layer: CV_8UC1, 1 = insulator.
cv::Mat InsulatorTruth(const cv::Mat& object_class);

}  // namespace ptisim::sim
