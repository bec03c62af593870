#include "slam/semantic/grid_roi.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "slam/core/check.h"

namespace ptisim::slam {

bool GridRoiOptions::Check() const {
  return cell_px_at_640 >= 1 && min_cells >= 1 && separation_cells >= 1;
}

int GridRoiOptions::CellPx(int image_width) const {
  PTISIM_CHECK(image_width > 0) << "image_width " << image_width;
  // Sec. 3.2: 10 x 10 px cells at 640 x 480; other sizes keep the same cell
  // size relative to the image (5 px at 320 px width).
  const long scaled =
      std::lround(cell_px_at_640 * static_cast<double>(image_width) / 640.0);
  return std::max(1, static_cast<int>(scaled));
}

namespace {

// Number of segmented pixels in each cell (rows x cols, CV_32S). Partial cells
// at the right and bottom edges are counted like full ones.
cv::Mat CountSemanticPixels(const cv::Mat& segmentation, int cell_px, int cols,
                            int rows) {
  cv::Mat counts = cv::Mat::zeros(rows, cols, CV_32S);
  for (int y = 0; y < segmentation.rows; ++y) {
    const uchar* pixel = segmentation.ptr<uchar>(y);
    int* count = counts.ptr<int>(y / cell_px);
    for (int x = 0; x < segmentation.cols; ++x) {
      if (pixel[x] != 0) ++count[x / cell_px];
    }
  }
  return counts;
}

// Labels (CV_32S, 0 = empty) grouping the object cells of `occupied` (CV_8U,
// 255 = object cell) so that two object cells share a label exactly when a
// chain of object cells joins them in which consecutive cells have fewer than
// `separation` empty cells between them, i.e. Chebyshev distance <= separation
// (Sec. 3.2: "RoIs which are two grids away from each other are regarded as
// independent"; one empty cell in between is a gap inside one object).
// Implementation: every object cell is grown into an s x s square (s =
// separation); two such squares touch (8-connected) iff their cells are at
// most s apart on both axes, so the 8-connected components of the dilated
// grid are the groups. The grid is padded so no square is clipped.
cv::Mat GroupObjectCells(const cv::Mat& occupied, int separation) {
  const int s = separation;
  cv::Mat padded;
  cv::copyMakeBorder(occupied, padded, s, s, s, s, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat grown;
  cv::dilate(padded, grown, cv::Mat::ones(s, s, CV_8U), cv::Point(0, 0), 1,
             cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat components;
  cv::connectedComponents(grown, components, 8, CV_32S);
  // Every object cell lies inside its own square, so it reads its group there.
  cv::Mat labels = cv::Mat::zeros(occupied.size(), CV_32S);
  components(cv::Rect(s, s, occupied.cols, occupied.rows)).copyTo(labels, occupied);
  return labels;
}

// Marks (255) the cells of `group` (CV_8U, 255 on the group's cells) that are
// not group cells and cannot reach the outside of the grid through non-group
// cells by edge-adjacent steps: the voids the group encloses (Sec. 3.2: "grids
// surrounded by RoIs are also merged"). Beyond the image counts as outside, so
// a notch open to the image border is not filled.
cv::Mat EnclosedCells(const cv::Mat& group) {
  cv::Mat padded;
  cv::copyMakeBorder(group, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::floodFill(padded, cv::Point(0, 0), cv::Scalar(128), nullptr, cv::Scalar(0),
                cv::Scalar(0), 4);
  cv::Mat enclosed = padded(cv::Rect(1, 1, group.cols, group.rows)) == 0;
  return enclosed;
}

// Cell owner grid (CV_32S, 0 = none): object cells keep their group label;
// enclosed empty cells are given to the enclosing group. Only empty cells are
// filled (another group's cells stay its own); a void inside two nested groups
// goes to the one with fewer object cells, the inner one. Each group is only
// examined inside its bounding box, so speckled masks with many small groups
// stay cheap.
cv::Mat AssignCells(const cv::Mat& labels, const cv::Mat& occupied) {
  double max_label = 0.0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  const int num_labels = static_cast<int>(max_label);
  std::vector<int> group_cells(num_labels + 1, 0);
  std::vector<cv::Rect> boxes(num_labels + 1);
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int label = labels.at<int>(r, c);
      if (label == 0) continue;
      const cv::Rect cell(c, r, 1, 1);
      boxes[label] = group_cells[label]++ == 0 ? cell : (boxes[label] | cell);
    }
  }
  cv::Mat owner = labels.clone();
  for (int label = 1; label <= num_labels; ++label) {
    // Groups of one or two rows or columns enclose nothing.
    const cv::Rect& box = boxes[label];
    if (box.width < 3 || box.height < 3) continue;
    const cv::Mat enclosed = EnclosedCells(labels(box) == label);
    for (int r = 0; r < box.height; ++r) {
      for (int c = 0; c < box.width; ++c) {
        if (enclosed.at<uchar>(r, c) == 0 ||
            occupied.at<uchar>(box.y + r, box.x + c) != 0) {
          continue;
        }
        int& current = owner.at<int>(box.y + r, box.x + c);
        if (current == 0 || group_cells[label] < group_cells[current]) current = label;
      }
    }
  }
  return owner;
}

// Pixel rectangle of cell (c, r), clipped to the image.
cv::Rect CellRect(const Eigen::Vector2i& cell, int cell_px, const cv::Size& image) {
  const cv::Rect full(cell.x() * cell_px, cell.y() * cell_px, cell_px, cell_px);
  return full & cv::Rect(0, 0, image.width, image.height);
}

GridRoi BuildRoi(std::vector<Eigen::Vector2i> cells, int cell_px, const cv::Mat& counts,
                 const cv::Size& image) {
  GridRoi roi;
  roi.cell_px = cell_px;
  roi.cells = std::move(cells);
  roi.mask = cv::Mat::zeros(image, CV_8UC1);
  Eigen::Vector2d centre_sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2i& cell : roi.cells) {
    const cv::Rect rect = CellRect(cell, cell_px, image);
    roi.mask(rect).setTo(255);
    roi.box_px = roi.box_px.area() == 0 ? rect : (roi.box_px | rect);
    centre_sum += Eigen::Vector2d(rect.x + 0.5 * (rect.width - 1),
                                  rect.y + 0.5 * (rect.height - 1));
    roi.semantic_pixels += counts.at<int>(cell.y(), cell.x());
    roi.touches_border = roi.touches_border || cell.x() == 0 || cell.y() == 0 ||
                         cell.x() == counts.cols - 1 || cell.y() == counts.rows - 1;
  }
  roi.centre_px = centre_sum / static_cast<double>(roi.cells.size());
  return roi;
}

}  // namespace

std::vector<GridRoi> ExtractGridRois(const cv::Mat& segmentation,
                                     const GridRoiOptions& options) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(!segmentation.empty() && segmentation.type() == CV_8UC1)
      << "segmentation must be a non-empty CV_8UC1 image";
  const int cell_px = options.CellPx(segmentation.cols);
  const int cols = (segmentation.cols + cell_px - 1) / cell_px;
  const int rows = (segmentation.rows + cell_px - 1) / cell_px;

  // Sec. 3.2: "the grids that contain semantic pixels are treated as the
  // object region"; a single segmented pixel makes an object cell.
  const cv::Mat counts = CountSemanticPixels(segmentation, cell_px, cols, rows);
  const cv::Mat occupied = counts > 0;
  const cv::Mat owner =
      AssignCells(GroupObjectCells(occupied, options.separation_cells), occupied);

  // Collect cells per owner in raster order; the RoIs come out in the order of
  // their first cell (an enclosed cell always has a group cell above it, so the
  // first cell of a RoI is an object cell).
  std::vector<int> order;                              // labels by first cell
  std::vector<std::vector<Eigen::Vector2i>> by_label;  // label -> cells
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int label = owner.at<int>(r, c);
      if (label == 0) continue;
      if (label >= static_cast<int>(by_label.size())) by_label.resize(label + 1);
      if (by_label[label].empty()) order.push_back(label);
      by_label[label].emplace_back(c, r);
    }
  }

  std::vector<GridRoi> rois;
  for (const int label : order) {
    // Sec. 3.2: "RoIs with a too small area are filtered" (incorrect
    // segmentation or distant objects); the area counts the filled voids.
    if (static_cast<int>(by_label[label].size()) < options.min_cells) continue;
    rois.push_back(
        BuildRoi(std::move(by_label[label]), cell_px, counts, segmentation.size()));
  }
  return rois;
}

double CellDistance(const GridRoi& roi, const Eigen::Vector2d& pixel) {
  PTISIM_CHECK(roi.cell_px >= 1);
  // Continuous cell coordinates: pixel x spans [x - 0.5, x + 0.5], so the
  // image edge x = -0.5 is cell coordinate 0; cell (c, r) is [c, c+1) x [r, r+1).
  const double u = (pixel.x() + 0.5) / roi.cell_px;
  const double v = (pixel.y() + 0.5) / roi.cell_px;
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2i& cell : roi.cells) {
    const double dx = std::max({cell.x() - u, 0.0, u - (cell.x() + 1)});
    const double dy = std::max({cell.y() - v, 0.0, v - (cell.y() + 1)});
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

}  // namespace ptisim::slam
