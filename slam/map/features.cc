#include "slam/map/features.h"

#include <algorithm>
#include <cmath>

namespace ptisim::slam {

ImageBounds ImageBounds::Of(const Camera& camera) {
  if (!camera.HasDistortion()) {
    return ImageBounds{-0.5, camera.width - 0.5, -0.5, camera.height - 0.5};
  }
  ImageBounds b{1e9, -1e9, 1e9, -1e9};
  const double w = camera.width - 0.5, h = camera.height - 0.5;
  for (const Eigen::Vector2d& corner :
       {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w, -0.5), Eigen::Vector2d(-0.5, h),
        Eigen::Vector2d(w, h)}) {
    const Eigen::Vector2d u = camera.UndistortPixel(corner);
    b.min_x = std::min(b.min_x, u.x());
    b.max_x = std::max(b.max_x, u.x());
    b.min_y = std::min(b.min_y, u.y());
    b.max_y = std::max(b.max_y, u.y());
  }
  return b;
}

FeatureGrid::FeatureGrid(const ImageBounds& bounds,
                         const std::vector<Eigen::Vector2d>& pixels,
                         const std::vector<int>& levels, double cell_px)
    : bounds_(bounds), cell_px_(cell_px), pixels_(pixels), levels_(levels) {
  cols_ =
      std::max(1, static_cast<int>(std::ceil((bounds.max_x - bounds.min_x) / cell_px)));
  rows_ =
      std::max(1, static_cast<int>(std::ceil((bounds.max_y - bounds.min_y) / cell_px)));
  cells_.assign(static_cast<size_t>(cols_ * rows_), {});
  for (size_t i = 0; i < pixels_.size(); ++i) {
    const int c = static_cast<int>((pixels_[i].x() - bounds.min_x) / cell_px);
    const int r = static_cast<int>((pixels_[i].y() - bounds.min_y) / cell_px);
    if (c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
    cells_[static_cast<size_t>(r * cols_ + c)].push_back(static_cast<int>(i));
  }
}

std::vector<int> FeatureGrid::InRadius(const Eigen::Vector2d& center, double radius_px,
                                       int min_level, int max_level) const {
  std::vector<int> found;
  if (cells_.empty()) return found;
  const int c0 = std::max(
      0,
      static_cast<int>(std::floor((center.x() - radius_px - bounds_.min_x) / cell_px_)));
  const int c1 = std::min(
      cols_ - 1,
      static_cast<int>(std::floor((center.x() + radius_px - bounds_.min_x) / cell_px_)));
  const int r0 = std::max(
      0,
      static_cast<int>(std::floor((center.y() - radius_px - bounds_.min_y) / cell_px_)));
  const int r1 = std::min(
      rows_ - 1,
      static_cast<int>(std::floor((center.y() + radius_px - bounds_.min_y) / cell_px_)));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      for (int i : cells_[static_cast<size_t>(r * cols_ + c)]) {
        const int level = levels_[static_cast<size_t>(i)];
        if (min_level >= 0 && level < min_level) continue;
        if (max_level >= 0 && level > max_level) continue;
        const Eigen::Vector2d d = pixels_[static_cast<size_t>(i)] - center;
        if (std::abs(d.x()) < radius_px && std::abs(d.y()) < radius_px)
          found.push_back(i);
      }
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

Features Features::From(std::vector<cv::KeyPoint> keypoints, cv::Mat descriptors,
                        const Camera& camera, const ImageBounds& bounds) {
  Features f;
  f.keypoints = std::move(keypoints);
  f.descriptors = std::move(descriptors);
  f.pixels.reserve(f.keypoints.size());
  std::vector<int> levels;
  levels.reserve(f.keypoints.size());
  for (const cv::KeyPoint& kp : f.keypoints) {
    const Eigen::Vector2d pixel(kp.pt.x, kp.pt.y);
    f.pixels.push_back(camera.HasDistortion() ? camera.UndistortPixel(pixel) : pixel);
    levels.push_back(kp.octave);
  }
  f.grid = FeatureGrid(bounds, f.pixels, levels);
  return f;
}

}  // namespace ptisim::slam
