#pragma once
// The features of one image, shared by frames and keyframes: keypoints as
// detected, their undistorted pixels, descriptors, a grid for radius lookups
// and (once computed) the bag-of-words vectors.

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/bow/bow_vector.h"
#include "slam/core/camera.h"

namespace ptisim::slam {

// Undistorted image bounds (the undistorted image may extend past the frame).
struct ImageBounds {
  double min_x = 0.0, max_x = 640.0, min_y = 0.0, max_y = 480.0;
  bool Contains(const Eigen::Vector2d& p) const {
    return p.x() >= min_x && p.x() < max_x && p.y() >= min_y && p.y() < max_y;
  }
  // Bounds of a camera's undistorted image (corners undistorted).
  static ImageBounds Of(const Camera& camera);
};

// Buckets keypoints into cells so that radius searches touch few of them.
class FeatureGrid {
 public:
  FeatureGrid() = default;
  // `pixels` and `levels` per keypoint; the grid keeps its own copy.
  FeatureGrid(const ImageBounds& bounds, const std::vector<Eigen::Vector2d>& pixels,
              const std::vector<int>& levels, double cell_px = 16.0);

  // Indices of keypoints within `radius_px` of `center` (square window, as
  // ORB-SLAM), whose level is in [min_level, max_level] (-1: no bound), in
  // increasing index order.
  std::vector<int> InRadius(const Eigen::Vector2d& center, double radius_px,
                            int min_level = -1, int max_level = -1) const;

 private:
  ImageBounds bounds_;
  double cell_px_ = 16.0;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<Eigen::Vector2d> pixels_;
  std::vector<int> levels_;
};

struct Features {
  std::vector<cv::KeyPoint> keypoints;  // as detected (distorted pixels, octave = level)
  std::vector<Eigen::Vector2d> pixels;  // undistorted pixels, same order
  cv::Mat descriptors;                  // CV_8U, 32 bytes per keypoint
  FeatureGrid grid;
  BowVector bow;                 // empty until ComputeBow
  FeatureVector feature_vector;  // node -> keypoint indices, for BoW matching

  // Undistorts the keypoints through `camera` and builds the grid.
  static Features From(std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
                       const Camera& camera, const ImageBounds& bounds);

  int size() const { return static_cast<int>(keypoints.size()); }
  int level(int i) const { return keypoints[static_cast<size_t>(i)].octave; }
  bool HasBow() const { return !bow.empty(); }
};

}  // namespace ptisim::slam
