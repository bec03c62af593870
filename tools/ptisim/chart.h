#pragma once
// Line and scatter charts drawn with OpenCV, for the PNG plots of run, sweep
// and stress reports (no Python needed): axes with round-number ticks, a
// grid, labelled series in a legend, vertical event markers. Images are RGB
// (slam::WriteImage's order).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ptisim::tools {

class Chart {
 public:
  Chart(std::string title, std::string x_label, std::string y_label,
        cv::Size size = {800, 560});

  // A polyline through `points` (data units); NaN y breaks the line.
  void Line(std::vector<cv::Point2d> points, cv::Scalar rgb, std::string label,
            int thickness = 2);
  // Markers at `points`.
  void Points(std::vector<cv::Point2d> points, cv::Scalar rgb, std::string label,
              int radius = 4);
  // A thin vertical line at `x` across the plot (events such as light steps).
  void Marker(double x, cv::Scalar rgb);
  // One data unit is as long on both axes (maps and trajectories).
  void EqualAspect() { equal_aspect_ = true; }
  // The y axis starts at 0 (errors, times).
  void YFromZero() { y_from_zero_ = true; }

  // The chart, CV_8UC3 RGB; an empty chart says "no data".
  cv::Mat Render() const;

 private:
  struct Series {
    std::vector<cv::Point2d> points;
    cv::Scalar rgb;
    std::string label;
    bool line = true;
    int size = 2;  // thickness or radius
  };
  // The plot's rectangle in the image and the data ranges it spans.
  struct Axes {
    cv::Rect plot;
    double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
    cv::Point ToPx(const cv::Point2d& p) const;  // data units -> image pixels
  };
  // The ranges of the data and markers, padded, from zero, equal aspect as
  // asked; false when there is no finite point.
  bool FitAxes(Axes* axes) const;
  void DrawFrame(const Axes& axes, cv::Mat* image) const;   // grid, ticks, labels
  void DrawData(const Axes& axes, cv::Mat* image) const;    // markers, series, clipped
  void DrawLegend(const Axes& axes, cv::Mat* image) const;  // in the emptiest corner

  std::string title_, x_label_, y_label_;
  cv::Size size_;
  std::vector<Series> series_;
  std::vector<std::pair<double, cv::Scalar>> markers_;
  bool equal_aspect_ = false;
  bool y_from_zero_ = false;
};

// Distinct colours for series i = 0, 1, ... (RGB).
cv::Scalar SeriesColour(int i);

}  // namespace ptisim::tools
