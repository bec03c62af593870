#pragma once
// The segmentation network of PTI-SLAM's segmentation thread (Section 3.2,
// Figure 3), as an interface: the tool hands in an implementation (PTI-Sim's
// simulated network, or masks read from a sequence folder), so slam/ never
// depends on where the masks come from.

#include <cstdint>

#include <opencv2/core.hpp>

#include "slam/core/time.h"

namespace ptisim::slam {

// What the segmentation thread gives a segmenter for one keyframe.
struct SegmentationInput {
  uint64_t frame_index = 0;  // index of the frame among those tracked
  TimestampNs t_ns = 0;      // its timestamp
  cv::Mat gray;              // the 8-bit grey image that was tracked
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // The object mask of a keyframe: CV_8UC1 of the image size, nonzero on
  // insulator pixels. Called from the segmentation thread only, one keyframe
  // at a time, in keyframe order.
  virtual cv::Mat Segment(const SegmentationInput& input) = 0;
};

}  // namespace ptisim::slam
