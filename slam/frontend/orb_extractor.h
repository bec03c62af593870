#pragma once
// ORB features spread uniformly over the image (Section 4.1: 1500 features,
// 8 pyramid levels, scale factor 1.2). FAST corners are detected per level in
// a grid of cells, with a lower threshold where a cell has none, and the
// strongest corners of each cell are kept so that texture-poor regions still
// contribute. Orientation by intensity centroid; rBRIEF descriptors (OpenCV).

#include <vector>

#include <opencv2/core.hpp>

#include "slam/core/camera_yaml.h"

namespace ptisim::slam {

// Keypoints of one image. Coordinates are in level-0 pixels (distorted, as
// detected); `octave` is the pyramid level, `size` the patch diameter at that
// level scaled to level 0, `angle` in degrees.
struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_8U, one 32-byte row per keypoint
};

class OrbExtractor {
 public:
  struct Options {
    int num_features = 1500;     // total over all levels (Section 4.1)
    int num_levels = 8;          // pyramid levels (Section 4.1)
    double scale_factor = 1.2;   // between levels (Section 4.1)
    int fast_threshold = 20;     // initial FAST threshold
    int min_fast_threshold = 7;  // retry threshold in cells with no corner
    // Grid cell edge of the uniform distribution at 640 px image width, grown
    // with wider images (CellPx) so that they have the same cells, and the
    // features the same spread: at a fixed 30 px, a 1024x768 frame of the
    // default orbit had 2.6 times the cells and kept 108 features on the near
    // ground where 640x480 keeps 406, the points that carry the parallax of
    // initialisation (48 px cells: 344). Narrower images keep 30 px, as the
    // search radii keep theirs (SearchRadiusScale).
    int cell_px_at_640 = 30;
    bool Check() const;
    // max(cell_px_at_640, round(cell_px_at_640 * image_width / 640)).
    int CellPx(int image_width) const;
    // The same settings as ORB-SLAM's ORBextractor.* keys, for the settings
    // files our sequences carry.
    OrbSlamExtractorSettings AsOrbSlamSettings() const;
  };

  explicit OrbExtractor(const Options& options);

  // Extracts features from an 8-bit grey image.
  OrbFeatures Extract(const cv::Mat& gray) const;

  const Options& options() const { return options_; }
  // Scale of `level` relative to level 0 (scale_factor^level).
  double LevelScale(int level) const { return level_scale_[level]; }
  // Measurement variance factor of `level` (LevelScale^2).
  double LevelSigma2(int level) const {
    return level_scale_[level] * level_scale_[level];
  }

 private:
  Options options_;
  std::vector<double> level_scale_;
  std::vector<int> features_per_level_;
};

}  // namespace ptisim::slam
