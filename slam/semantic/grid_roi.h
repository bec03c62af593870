#pragma once
// Grid-based regions of interest on a keyframe's segmentation (PTI-SLAM,
// Section 3.2): the image is cut into square cells (10 x 10 px at 640 x 480),
// cells holding segmented pixels are object cells, object cells close to each
// other form one RoI, empty cells enclosed by a RoI are merged into it (voids
// from reflections), and RoIs with too few cells are dropped. The RoIs feed
// the semi-dense mapping (Section 3.2.1) and the object association (3.2.3).

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace ptisim::slam {

struct GridRoiOptions {
  int cell_px_at_640 =
      10;             // cell size at 640 px image width; scaled with width (Sec. 3.2)
  int min_cells = 4;  // RoIs with fewer cells (after void filling) are dropped
  int separation_cells =
      2;  // cells this many (or more) empty cells apart belong to separate RoIs

  // True when every field is at least 1.
  bool Check() const;
  // Cell size in pixels for an image `image_width` px wide:
  // max(1, round(cell_px_at_640 * image_width / 640)).
  int CellPx(int image_width) const;
};

struct GridRoi {
  int cell_px = 10;                    // cell size used, pixels
  std::vector<Eigen::Vector2i> cells;  // (column, row) of each cell, raster order
  cv::Rect box_px;  // pixel bounding box of the cells, clipped to the image
  cv::Mat mask;     // CV_8UC1, image size, 255 on the RoI's cells
  bool touches_border =
      false;                  // has a cell in the grid's outer ring (Sec. 4.4: not used)
  Eigen::Vector2d centre_px;  // mean of the cell centres, pixels
  int semantic_pixels = 0;    // segmented pixels inside it
};

// RoIs of a segmentation (CV_8UC1, nonzero = object), deterministic order (first cell in
// raster order). Cells with >= 1 semantic pixel are object cells; empty cells enclosed by
// one RoI's cells are merged into it (voids from misdetection); small RoIs dropped.
// Partial cells at the right and bottom edges count as cells.
std::vector<GridRoi> ExtractGridRois(const cv::Mat& segmentation,
                                     const GridRoiOptions& options);

// Euclidean distance, in cells, between a pixel (OpenCV convention: (0, 0) is the centre
// of the top-left pixel) and the nearest cell square of `roi`; 0 inside a cell, infinity
// for a RoI without cells. Used by the 2-D association gate of Sec. 3.2.3.
double CellDistance(const GridRoi& roi, const Eigen::Vector2d& pixel);

}  // namespace ptisim::slam
