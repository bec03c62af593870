#include "slam/semantic/grid_roi.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

// 640 x 480 segmentation (10 px cells: a 64 x 48 grid) with nothing segmented.
cv::Mat EmptyMask(int width = 640, int height = 480) {
  return cv::Mat::zeros(height, width, CV_8UC1);
}

// Marks the pixels of cells [c0, c1] x [r0, r1] (inclusive) of a 10 px grid.
void FillCells(cv::Mat& mask, int c0, int r0, int c1, int r1) {
  mask(cv::Rect(c0 * 10, r0 * 10, (c1 - c0 + 1) * 10, (r1 - r0 + 1) * 10)).setTo(255);
}

TEST(GridRoiOptions, CellSizeScalesWithWidth) {
  const GridRoiOptions options;
  EXPECT_TRUE(options.Check());
  EXPECT_EQ(options.CellPx(640), 10);
  EXPECT_EQ(options.CellPx(320), 5);
  EXPECT_EQ(options.CellPx(1280), 20);
  EXPECT_EQ(options.CellPx(10), 1);  // never below one pixel
  GridRoiOptions bad;
  bad.separation_cells = 0;
  EXPECT_FALSE(bad.Check());
}

TEST(GridRoi, EmptyMaskGivesNoRoi) {
  EXPECT_TRUE(ExtractGridRois(EmptyMask(), GridRoiOptions()).empty());
}

TEST(GridRoi, OneBlobGivesOneRoiWithItsCellsAndBox) {
  cv::Mat mask = EmptyMask();
  // Pixels x in [105, 134], y in [201, 215]: cells columns 10..13, rows 20..21.
  mask(cv::Rect(105, 201, 30, 15)).setTo(255);
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 1u);
  const GridRoi& roi = rois[0];
  EXPECT_EQ(roi.cell_px, 10);
  ASSERT_EQ(roi.cells.size(), 8u);
  // Raster order: row 20 then row 21, columns increasing.
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(roi.cells[i], Eigen::Vector2i(10 + i % 4, 20 + i / 4)) << i;
  }
  EXPECT_EQ(roi.box_px, cv::Rect(100, 200, 40, 20));
  EXPECT_EQ(roi.semantic_pixels, 30 * 15);
  EXPECT_FALSE(roi.touches_border);
  // Cell centres 104.5 .. 134.5 and 204.5, 214.5.
  EXPECT_NEAR(roi.centre_px.x(), 119.5, 1e-12);
  EXPECT_NEAR(roi.centre_px.y(), 209.5, 1e-12);
  ASSERT_EQ(roi.mask.type(), CV_8UC1);
  ASSERT_EQ(roi.mask.size(), mask.size());
  EXPECT_EQ(cv::countNonZero(roi.mask), 40 * 20);
  EXPECT_EQ(cv::countNonZero(roi.mask(roi.box_px)), 40 * 20);
}

TEST(GridRoi, SinglePixelMakesACell) {
  cv::Mat mask = EmptyMask();
  FillCells(mask, 20, 20, 21, 20);  // two full cells
  mask.at<uchar>(215, 229) = 255;   // one pixel in cell (22, 21)
  mask.at<uchar>(219, 200) = 255;   // one pixel in cell (20, 21)
  GridRoiOptions options;
  options.min_cells = 1;
  const std::vector<GridRoi> rois = ExtractGridRois(mask, options);
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(rois[0].cells.size(), 4u);
  EXPECT_EQ(rois[0].semantic_pixels, 202);
}

TEST(GridRoi, VoidInsideInsulatorIsFilled) {
  // A vertical insulator string 4 cells wide, 12 tall, with a reflection void
  // of 2 x 3 cells (not touching its outline) and a void of a few pixels.
  cv::Mat mask = EmptyMask();
  FillCells(mask, 30, 10, 33, 21);
  mask(cv::Rect(310, 130, 20, 30)).setTo(0);  // cells (31..32, 13..15) empty
  mask(cv::Rect(312, 192, 5, 5)).setTo(0);  // inside cell (31, 19): still an object cell
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(rois[0].cells.size(), 48u);  // every cell of the 4 x 12 block
  EXPECT_EQ(rois[0].box_px, cv::Rect(300, 100, 40, 120));
  EXPECT_EQ(rois[0].semantic_pixels, 40 * 120 - 20 * 30 - 25);
  EXPECT_EQ(cv::countNonZero(rois[0].mask), 40 * 120);
  EXPECT_EQ(rois[0].mask.at<uchar>(145, 320), 255);
}

TEST(GridRoi, NotchOpenToTheOutsideIsNotFilled) {
  // A U shape: the notch reaches the outside through its open top.
  cv::Mat mask = EmptyMask();
  FillCells(mask, 10, 10, 10, 15);
  FillCells(mask, 14, 10, 14, 15);
  FillCells(mask, 10, 16, 14, 16);
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(rois[0].cells.size(), 6u + 6u + 5u);
}

TEST(GridRoi, OneEmptyCellApartMergesTwoApartSeparates) {
  // Blobs A and B with one empty cell column between them: one RoI (the gap
  // cells are not added). Blob C two empty columns right of B: separate.
  cv::Mat mask = EmptyMask();
  FillCells(mask, 10, 10, 11, 11);  // A: columns 10-11
  FillCells(mask, 13, 10, 14, 11);  // B: columns 13-14 (column 12 empty)
  FillCells(mask, 17, 10, 18, 11);  // C: columns 17-18 (columns 15-16 empty)
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 2u);
  EXPECT_EQ(rois[0].cells.size(), 8u);
  EXPECT_EQ(rois[0].box_px, cv::Rect(100, 100, 50, 20));
  EXPECT_EQ(rois[0].mask.at<uchar>(105, 125), 0);  // gap column not in the mask
  EXPECT_EQ(rois[1].cells.size(), 4u);
  EXPECT_EQ(rois[1].box_px, cv::Rect(170, 100, 20, 20));
}

TEST(GridRoi, DiagonalGapFollowsTheSameRule) {
  cv::Mat mask = EmptyMask();
  FillCells(mask, 10, 10, 11, 11);
  FillCells(mask, 13, 13, 14, 14);  // one empty cell diagonally: merge
  FillCells(mask, 30, 10, 31, 11);
  FillCells(mask, 34, 14, 35, 15);  // two empty cells diagonally: separate
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 3u);
  EXPECT_EQ(rois[0].cells.size(), 8u);
  EXPECT_EQ(rois[1].cells.size(), 4u);
  EXPECT_EQ(rois[2].cells.size(), 4u);
  EXPECT_EQ(rois[2].cells[0], Eigen::Vector2i(34, 14));
}

TEST(GridRoi, SeparationOptionIsHonoured) {
  cv::Mat mask = EmptyMask();
  FillCells(mask, 10, 10, 11, 11);
  FillCells(mask, 15, 10, 16, 11);  // three empty columns between
  GridRoiOptions options;
  EXPECT_EQ(ExtractGridRois(mask, options).size(), 2u);
  options.separation_cells = 4;
  EXPECT_EQ(ExtractGridRois(mask, options).size(), 1u);
  // Touching cells only: a diagonal neighbour of A joins it, a cell one empty
  // column from A stays alone.
  options.separation_cells = 1;
  options.min_cells = 1;
  FillCells(mask, 12, 12, 12, 12);
  FillCells(mask, 13, 10, 13, 10);
  const std::vector<GridRoi> rois = ExtractGridRois(mask, options);
  ASSERT_EQ(rois.size(), 3u);
  EXPECT_EQ(rois[0].cells.size(), 5u);
  EXPECT_EQ(rois[1].cells.size(), 1u);
  EXPECT_EQ(rois[1].cells[0], Eigen::Vector2i(13, 10));
  EXPECT_EQ(rois[2].cells.size(), 4u);
}

TEST(GridRoi, SmallSpeckIsDropped) {
  cv::Mat mask = EmptyMask();
  FillCells(mask, 40, 30, 41, 30);  // 2 cells: dropped
  FillCells(mask, 10, 10, 11, 11);  // 4 cells: kept
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(rois[0].cells[0], Eigen::Vector2i(10, 10));
}

TEST(GridRoi, OrderIsFirstCellInRasterOrder) {
  cv::Mat mask = EmptyMask();
  FillCells(mask, 50, 5, 51, 30);  // tall blob to the right, starts on row 5
  FillCells(mask, 5, 8, 6, 9);     // small blob to the left, starts on row 8
  FillCells(mask, 20, 5, 21, 6);   // starts on row 5, left of the tall one
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 3u);
  EXPECT_EQ(rois[0].cells[0], Eigen::Vector2i(20, 5));
  EXPECT_EQ(rois[1].cells[0], Eigen::Vector2i(50, 5));
  EXPECT_EQ(rois[2].cells[0], Eigen::Vector2i(5, 8));
}

TEST(GridRoi, BorderFlagAndPartialEdgeCells) {
  // 645 x 483 image: cell 10 px, so a 65 x 49 grid whose last column is 5 px
  // wide and last row 3 px tall.
  cv::Mat mask = EmptyMask(645, 483);
  mask(cv::Rect(625, 470, 20, 13)).setTo(255);  // bottom-right corner
  mask(cv::Rect(300, 200, 30, 30)).setTo(255);  // interior
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 2u);
  EXPECT_FALSE(rois[0].touches_border);
  const GridRoi& corner = rois[1];
  EXPECT_TRUE(corner.touches_border);
  // Columns 62..64 (last partial), rows 47..48 (last partial).
  EXPECT_EQ(corner.cells.size(), 6u);
  EXPECT_EQ(corner.cells.back(), Eigen::Vector2i(64, 48));
  EXPECT_EQ(corner.box_px, cv::Rect(620, 470, 25, 13));
  EXPECT_EQ(cv::countNonZero(corner.mask), 25 * 13);

  // A RoI one cell in from the edge does not touch the border.
  cv::Mat inner = EmptyMask();
  FillCells(inner, 1, 1, 2, 2);
  ASSERT_EQ(ExtractGridRois(inner, GridRoiOptions()).size(), 1u);
  EXPECT_FALSE(ExtractGridRois(inner, GridRoiOptions())[0].touches_border);
  FillCells(inner, 0, 1, 0, 1);
  EXPECT_TRUE(ExtractGridRois(inner, GridRoiOptions())[0].touches_border);
}

TEST(GridRoi, HalfResolutionUsesFivePixelCells) {
  cv::Mat mask = EmptyMask(320, 240);
  mask(cv::Rect(50, 50, 10, 10)).setTo(255);  // 2 x 2 cells of 5 px
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(rois[0].cell_px, 5);
  ASSERT_EQ(rois[0].cells.size(), 4u);
  EXPECT_EQ(rois[0].cells[0], Eigen::Vector2i(10, 10));
  EXPECT_EQ(rois[0].box_px, cv::Rect(50, 50, 10, 10));
}

TEST(GridRoi, NestedRoiKeepsItsCellsAndTheInnerVoid) {
  // A ring 11 x 11 cells with, 3 empty cells inside it, a small ring whose
  // centre cell is a void: the small ring stays separate and gets its void;
  // the outer ring gets every other enclosed empty cell.
  cv::Mat mask = EmptyMask();
  FillCells(mask, 10, 10, 20, 20);
  mask(cv::Rect(110, 110, 90, 90)).setTo(0);
  FillCells(mask, 14, 14, 16, 16);
  mask(cv::Rect(150, 150, 10, 10)).setTo(0);
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 2u);
  EXPECT_EQ(rois[0].cells.size(), 121u - 9u);
  EXPECT_EQ(rois[1].cells.size(), 9u);
}

// Reference grouping by brute force: object cells at Chebyshev distance <=
// `separation` are linked; returns the groups as sorted cell lists.
std::set<std::vector<std::pair<int, int>>> NaiveGroups(
    const std::vector<std::pair<int, int>>& cells, int separation) {
  std::vector<int> parent(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) parent[i] = static_cast<int>(i);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i];
    return i;
  };
  for (size_t i = 0; i < cells.size(); ++i) {
    for (size_t j = i + 1; j < cells.size(); ++j) {
      const int d = std::max(std::abs(cells[i].first - cells[j].first),
                             std::abs(cells[i].second - cells[j].second));
      if (d <= separation) parent[find(static_cast<int>(i))] = find(static_cast<int>(j));
    }
  }
  std::vector<std::vector<std::pair<int, int>>> by_root(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) {
    by_root[find(static_cast<int>(i))].push_back(cells[i]);
  }
  std::set<std::vector<std::pair<int, int>>> groups;
  for (auto& group : by_root) {
    if (group.empty()) continue;
    std::sort(group.begin(), group.end());
    groups.insert(group);
  }
  return groups;
}

TEST(GridRoi, GroupingMatchesBruteForceOnRandomGrids) {
  Rng rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const int separation = 1 + trial % 3;
    // A 64 x 48 image has 1 px cells (10 * 64 / 640): one pixel per cell.
    cv::Mat mask = EmptyMask(64, 48);
    std::vector<std::pair<int, int>> cells;  // (column, row)
    for (int r = 0; r < 48; ++r) {
      for (int c = 0; c < 64; ++c) {
        if (rng.Uniform() < 0.06) {
          mask.at<uchar>(r, c) = 255;
          cells.emplace_back(c, r);
        }
      }
    }
    GridRoiOptions options;
    options.separation_cells = separation;
    options.min_cells = 1;
    std::set<std::vector<std::pair<int, int>>> found;
    for (const GridRoi& roi : ExtractGridRois(mask, options)) {
      std::vector<std::pair<int, int>> object_cells;  // without the filled voids
      for (const Eigen::Vector2i& cell : roi.cells) {
        if (mask.at<uchar>(cell.y(), cell.x()) != 0) {
          object_cells.emplace_back(cell.x(), cell.y());
        }
      }
      std::sort(object_cells.begin(), object_cells.end());
      found.insert(object_cells);
    }
    EXPECT_EQ(found, NaiveGroups(cells, separation)) << "trial " << trial;
  }
}

TEST(CellDistance, ZeroInsideAndEuclideanOutside) {
  cv::Mat mask = EmptyMask();
  FillCells(mask, 10, 10, 11, 11);  // pixels [100, 119] x [100, 119]
  const std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(CellDistance(rois[0], Eigen::Vector2d(110, 110)), 0.0);
  EXPECT_EQ(CellDistance(rois[0], Eigen::Vector2d(99.5, 100)), 0.0);  // on the edge
  // 30 px right of the RoI's right edge (x = 119.5): 3 cells.
  EXPECT_NEAR(CellDistance(rois[0], Eigen::Vector2d(149.5, 110)), 3.0, 1e-12);
  // 30 px right and 40 px below the bottom-right corner: 5 cells.
  EXPECT_NEAR(CellDistance(rois[0], Eigen::Vector2d(149.5, 159.5)), 5.0, 1e-12);
  EXPECT_NEAR(CellDistance(rois[0], Eigen::Vector2d(79.5, 110)), 2.0, 1e-12);
  GridRoi none;
  EXPECT_EQ(CellDistance(none, Eigen::Vector2d(0, 0)),
            std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace ptisim::slam
