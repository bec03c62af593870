#pragma once
// One tracked camera image: its features, pose estimate and the map points
// its keypoints matched.

#include <cstdint>
#include <vector>

#include "slam/core/time.h"
#include "slam/core/transform.h"
#include "slam/map/map.h"

namespace ptisim::slam {

struct Frame {
  uint64_t index = 0;  // position in the input sequence
  TimestampNs t_ns = 0;
  Features features;
  Rigid3d cam_from_world;
  std::vector<PointId> points;  // per keypoint; kNoId when unmatched
  std::vector<bool> outlier;    // per keypoint, set by pose optimisation
  KeyframeId reference_keyframe = kNoId;

  // Clears all matches (sizes follow the features).
  void ResetMatches() {
    points.assign(features.keypoints.size(), kNoId);
    outlier.assign(features.keypoints.size(), false);
  }
  // Number of matched keypoints that are not outliers.
  int InlierCount() const {
    int n = 0;
    for (size_t i = 0; i < points.size(); ++i) n += points[i] != kNoId && !outlier[i];
    return n;
  }
};

}  // namespace ptisim::slam
