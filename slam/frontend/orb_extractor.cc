#include "slam/frontend/orb_extractor.h"

#include <algorithm>
#include <array>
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
// The moments are sums of integers, so integer accumulation is exact.
float IntensityCentroidAngleDeg(const cv::Mat& image, cv::Point2f pt) {
  static const std::array<int, kHalfPatch + 1> kHalfWidth = [] {
    std::array<int, kHalfPatch + 1> widths{};
    for (int v = 0; v <= kHalfPatch; ++v) {
      widths[v] = static_cast<int>(std::sqrt(kHalfPatch * kHalfPatch - v * v + 0.5));
    }
    return widths;
  }();
  const int cx = cvRound(pt.x), cy = cvRound(pt.y);
  int m01 = 0, m10 = 0;
  for (int v = -kHalfPatch; v <= kHalfPatch; ++v) {
    const int half_width = kHalfWidth[std::abs(v)];
    const uint8_t* row = image.ptr<uint8_t>(cy + v) + cx;
    int row_sum = 0;
    for (int u = -half_width; u <= half_width; ++u) {
      m10 += u * row[u];
      row_sum += row[u];
    }
    m01 += v * row_sum;
  }
  float angle = static_cast<float>(
      std::atan2(static_cast<double>(m01), static_cast<double>(m10)) * 180.0 / CV_PI);
  if (angle < 0.0f) angle += 360.0f;
  return angle;
}

// Strongest first; ties broken by position so the order is total.
bool StrongerCorner(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
  return a.pt.x < b.pt.x;
}

// FAST corners with non-maximum suppression inside `region` of `image`, in
// image pixels.
std::vector<cv::KeyPoint> FastCorners(const cv::Mat& image, const cv::Rect& region,
                                      int threshold) {
  std::vector<cv::KeyPoint> corners;
  cv::FAST(image(region), corners, threshold, true);
  for (cv::KeyPoint& kp : corners) {
    kp.pt.x += static_cast<float>(region.x);
    kp.pt.y += static_cast<float>(region.y);
  }
  return corners;
}

// Corners of one pyramid level spread over a grid of cells. Every cell keeps
// its corners above `strong_threshold`, strongest first; a cell with none
// retries FAST at `weak_threshold` and keeps only its single best corner.
//
// The retry runs on the cell grown by 4 pixels (the FAST circle's radius 3 plus
// the suppression neighbour) and clipped to `inner`, so it finds exactly the
// corners that a low-threshold pass over the whole of `inner` would find in
// that cell: a strong corner never loses suppression to a weak neighbour, and
// FAST scores do not depend on the threshold.
std::vector<std::vector<cv::KeyPoint>> CornersPerCell(const cv::Mat& image,
                                                      const cv::Rect& inner, int cell_px,
                                                      int strong_threshold,
                                                      int weak_threshold) {
  const int cols = std::max(1, (image.cols + cell_px - 1) / cell_px);
  const int rows = std::max(1, (image.rows + cell_px - 1) / cell_px);
  std::vector<std::vector<cv::KeyPoint>> cells(static_cast<size_t>(cols * rows));
  for (const cv::KeyPoint& kp : FastCorners(image, inner, strong_threshold)) {
    const int c = static_cast<int>(kp.pt.x) / cell_px;
    const int r = static_cast<int>(kp.pt.y) / cell_px;
    cells[static_cast<size_t>(r * cols + c)].push_back(kp);
  }
  constexpr int kRetryMargin = 4;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      std::vector<cv::KeyPoint>& cell = cells[static_cast<size_t>(r * cols + c)];
      if (!cell.empty()) {
        std::sort(cell.begin(), cell.end(), StrongerCorner);
        continue;
      }
      const cv::Rect cell_rect(c * cell_px, r * cell_px, cell_px, cell_px);
      const cv::Rect grown(cell_rect.x - kRetryMargin, cell_rect.y - kRetryMargin,
                           cell_px + 2 * kRetryMargin, cell_px + 2 * kRetryMargin);
      const cv::Rect region = grown & inner;
      if (region.empty()) continue;
      const cv::KeyPoint* best = nullptr;
      const std::vector<cv::KeyPoint> weak = FastCorners(image, region, weak_threshold);
      for (const cv::KeyPoint& kp : weak) {
        if (!cell_rect.contains(
                cv::Point(static_cast<int>(kp.pt.x), static_cast<int>(kp.pt.y))))
          continue;
        if (best == nullptr || StrongerCorner(kp, *best)) best = &kp;
      }
      if (best != nullptr) cell.push_back(*best);
    }
  }
  return cells;
}

// Picks up to `quota` corners round after round, each cell giving its next
// strongest corner, so that corners spread over the image.
std::vector<cv::KeyPoint> PickRoundRobin(
    const std::vector<std::vector<cv::KeyPoint>>& cells, int quota) {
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
         min_fast_threshold <= fast_threshold && cell_px_at_640 >= 8;
}

int OrbExtractor::Options::CellPx(int image_width) const {
  return std::max(cell_px_at_640,
                  static_cast<int>(std::lround(cell_px_at_640 * image_width / 640.0)));
}

OrbSlamExtractorSettings OrbExtractor::Options::AsOrbSlamSettings() const {
  return {num_features, scale_factor, num_levels, fast_threshold, min_fast_threshold};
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
  const int cell_px = options_.CellPx(gray.cols);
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
    const cv::Rect inner(kEdgeThreshold, kEdgeThreshold,
                         level_image.cols - 2 * kEdgeThreshold,
                         level_image.rows - 2 * kEdgeThreshold);
    std::vector<cv::KeyPoint> keypoints = PickRoundRobin(
        CornersPerCell(level_image, inner, cell_px, options_.fast_threshold,
                       options_.min_fast_threshold),
        features_per_level_[level]);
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
