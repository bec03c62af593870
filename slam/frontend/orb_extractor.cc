#include "slam/frontend/orb_extractor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/core/check.h"

namespace ptisim::slam {
namespace {

constexpr int kPatchSize = 31;      // rBRIEF patch diameter, pixels
constexpr int kHalfPatch = 15;      // radius of the orientation disc
constexpr int kEdgeThreshold = 19;  // no corner closer than this to a level's border

// Orientation by intensity centroid (Rublee et al.) over a disc of radius 15.
float IntensityCentroidAngleDeg(const cv::Mat& image, cv::Point2f pt) {
  const int cx = cvRound(pt.x), cy = cvRound(pt.y);
  double m01 = 0.0, m10 = 0.0;
  for (int v = -kHalfPatch; v <= kHalfPatch; ++v) {
    const int half_width =
        static_cast<int>(std::sqrt(kHalfPatch * kHalfPatch - v * v + 0.5));
    const uint8_t* row = image.ptr<uint8_t>(cy + v);
    for (int u = -half_width; u <= half_width; ++u) {
      const double value = row[cx + u];
      m10 += u * value;
      m01 += v * value;
    }
  }
  float angle = static_cast<float>(std::atan2(m01, m10) * 180.0 / CV_PI);
  if (angle < 0.0f) angle += 360.0f;
  return angle;
}

// Picks up to `quota` corners spread over a grid of cells: round after round,
// each cell gives its next strongest corner. Weak corners (below the normal
// FAST threshold) are only taken as the single pick of a cell with no strong
// corner, which is what retrying FAST with a low threshold in such a cell does.
std::vector<cv::KeyPoint> DistributeOverCells(std::vector<cv::KeyPoint> corners,
                                              cv::Size size, int cell_px, int quota,
                                              int strong_threshold) {
  const int cols = std::max(1, (size.width + cell_px - 1) / cell_px);
  const int rows = std::max(1, (size.height + cell_px - 1) / cell_px);
  std::vector<std::vector<cv::KeyPoint>> cells(static_cast<size_t>(cols * rows));
  for (const cv::KeyPoint& kp : corners) {
    const int c = std::min(cols - 1, static_cast<int>(kp.pt.x) / cell_px);
    const int r = std::min(rows - 1, static_cast<int>(kp.pt.y) / cell_px);
    cells[static_cast<size_t>(r * cols + c)].push_back(kp);
  }
  for (auto& cell : cells) {
    std::sort(cell.begin(), cell.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      if (a.response != b.response) return a.response > b.response;
      if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
      return a.pt.x < b.pt.x;
    });
    const bool has_strong = !cell.empty() && cell.front().response >= strong_threshold;
    if (has_strong) {
      cell.erase(std::remove_if(cell.begin(), cell.end(),
                                [&](const cv::KeyPoint& kp) {
                                  return kp.response < strong_threshold;
                                }),
                 cell.end());
    } else if (cell.size() > 1) {
      cell.resize(1);
    }
  }
  std::vector<cv::KeyPoint> picked;
  picked.reserve(static_cast<size_t>(quota));
  for (size_t rank = 0; static_cast<int>(picked.size()) < quota; ++rank) {
    bool any = false;
    for (const auto& cell : cells) {
      if (rank >= cell.size()) continue;
      any = true;
      picked.push_back(cell[rank]);
      if (static_cast<int>(picked.size()) == quota) break;
    }
    if (!any) break;
  }
  return picked;
}

}  // namespace

bool OrbExtractor::Options::Check() const {
  return num_features > 0 && num_levels >= 1 && scale_factor > 1.0 &&
         fast_threshold > 0 && min_fast_threshold > 0 &&
         min_fast_threshold <= fast_threshold && cell_size_px >= 8;
}

OrbExtractor::OrbExtractor(const Options& options) : options_(options) {
  PTISIM_CHECK(options_.Check());
  level_scale_.resize(static_cast<size_t>(options_.num_levels));
  for (int level = 0; level < options_.num_levels; ++level) {
    level_scale_[level] = std::pow(options_.scale_factor, level);
  }
  // Quotas fall geometrically with the level (factor 1/scale), as ORB-SLAM
  // distributes them; the remainder goes to the top level.
  const double factor = 1.0 / options_.scale_factor;
  double quota = options_.num_features * (1.0 - factor) /
                 (1.0 - std::pow(factor, options_.num_levels));
  int assigned = 0;
  for (int level = 0; level < options_.num_levels - 1; ++level) {
    features_per_level_.push_back(static_cast<int>(std::lround(quota)));
    assigned += features_per_level_.back();
    quota *= factor;
  }
  features_per_level_.push_back(std::max(0, options_.num_features - assigned));
}

OrbFeatures OrbExtractor::Extract(const cv::Mat& gray) const {
  PTISIM_CHECK(gray.type() == CV_8UC1 && !gray.empty());
  // One rBRIEF engine for a single level: we hand it each pyramid level with
  // keypoints in that level's pixels, orientation already set.
  cv::Ptr<cv::ORB> brief = cv::ORB::create(options_.num_features, 1.2f, 1, kEdgeThreshold,
                                           0, 2, cv::ORB::FAST_SCORE, kPatchSize);
  OrbFeatures result;
  std::vector<cv::Mat> descriptor_blocks;
  cv::Mat level_image = gray;
  for (int level = 0; level < options_.num_levels; ++level) {
    const double scale = level_scale_[level];
    if (level > 0) {
      const cv::Size size(static_cast<int>(std::lround(gray.cols / scale)),
                          static_cast<int>(std::lround(gray.rows / scale)));
      if (size.width <= 2 * kEdgeThreshold + 2 || size.height <= 2 * kEdgeThreshold + 2)
        break;
      cv::resize(gray, level_image, size, 0, 0, cv::INTER_LINEAR);
    }
    // Corners at the low threshold once; strong ones are a subset.
    const cv::Rect inner(kEdgeThreshold, kEdgeThreshold,
                         level_image.cols - 2 * kEdgeThreshold,
                         level_image.rows - 2 * kEdgeThreshold);
    std::vector<cv::KeyPoint> corners;
    cv::FAST(level_image(inner), corners, options_.min_fast_threshold, true);
    for (cv::KeyPoint& kp : corners) {
      kp.pt.x += inner.x;
      kp.pt.y += inner.y;
    }
    std::vector<cv::KeyPoint> keypoints =
        DistributeOverCells(std::move(corners), level_image.size(), options_.cell_size_px,
                            features_per_level_[level], options_.fast_threshold);
    for (cv::KeyPoint& kp : keypoints) {
      kp.angle = IntensityCentroidAngleDeg(level_image, kp.pt);
      kp.octave = 0;
      kp.size = kPatchSize;
    }
    cv::Mat descriptors;
    brief->compute(level_image, keypoints, descriptors);
    // Pixel centres map between levels as cv::resize aligns them:
    // x0 = (x + 0.5) * s - 0.5, with the exact per-axis scale of the level.
    const float sx = static_cast<float>(gray.cols) / level_image.cols;
    const float sy = static_cast<float>(gray.rows) / level_image.rows;
    for (cv::KeyPoint& kp : keypoints) {
      kp.pt.x = (kp.pt.x + 0.5f) * sx - 0.5f;
      kp.pt.y = (kp.pt.y + 0.5f) * sy - 0.5f;
      kp.size = static_cast<float>(kPatchSize * scale);
      kp.octave = level;
      result.keypoints.push_back(kp);
    }
    if (!descriptors.empty()) descriptor_blocks.push_back(descriptors);
  }
  if (!descriptor_blocks.empty()) cv::vconcat(descriptor_blocks, result.descriptors);
  PTISIM_CHECK(result.descriptors.rows == static_cast<int>(result.keypoints.size()));
  return result;
}

}  // namespace ptisim::slam
