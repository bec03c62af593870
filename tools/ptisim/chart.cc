#include "tools/ptisim/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace ptisim::tools {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTextScale = 0.45;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);
const cv::Scalar kPaper(255, 255, 255);  // background

// Tick spacing of 1, 2 or 5 times a power of ten giving about `count` ticks.
double TickStep(double span, int count) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

std::string TickText(double value, double step) {
  char buffer[32];
  const int digits = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits,
                std::abs(value) < step * 1e-6 ? 0.0 : value);
  return buffer;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
  // Padded by 5 % (a unit around a single value).
  void Pad() {
    const double span = hi - lo;
    const double pad = span > 0 ? 0.05 * span : std::max(1.0, std::abs(lo) * 0.1);
    lo -= pad;
    hi += pad;
  }
};

}  // namespace

Chart::Chart(std::string title, std::string x_label, std::string y_label, cv::Size size)
    : title_(std::move(title)),
      x_label_(std::move(x_label)),
      y_label_(std::move(y_label)),
      size_(size) {}

void Chart::Line(std::vector<cv::Point2d> points, cv::Scalar rgb, std::string label,
                 int thickness) {
  series_.push_back({std::move(points), rgb, std::move(label), true, thickness});
}

void Chart::Points(std::vector<cv::Point2d> points, cv::Scalar rgb, std::string label,
                   int radius) {
  series_.push_back({std::move(points), rgb, std::move(label), false, radius});
}

void Chart::Marker(double x, cv::Scalar rgb) { markers_.push_back({x, rgb}); }

cv::Point Chart::Axes::ToPx(const cv::Point2d& p) const {
  return cv::Point(
      static_cast<int>(std::lround(plot.x + (p.x - x_lo) / (x_hi - x_lo) * plot.width)),
      static_cast<int>(std::lround(plot.y + plot.height -
                                   (p.y - y_lo) / (y_hi - y_lo) * plot.height)));
}

bool Chart::FitAxes(Axes* axes) const {
  Range x, y;
  for (const Series& s : series_) {
    for (const cv::Point2d& p : s.points) {
      if (!std::isfinite(p.y)) continue;
      x.Add(p.x);
      y.Add(p.y);
    }
  }
  if (x.empty() || y.empty()) return false;
  for (const auto& [mx, colour] : markers_) x.Add(mx);
  if (y_from_zero_) y.lo = std::min(y.lo, 0.0);
  x.Pad();
  y.Pad();
  if (y_from_zero_ && y.lo < 0 && y.lo > -0.2 * (y.hi - y.lo)) y.lo = 0.0;
  const cv::Rect& plot = axes->plot;
  if (equal_aspect_) {
    // Widen the narrower range so a unit has one length in pixels.
    const double sx = (x.hi - x.lo) / plot.width, sy = (y.hi - y.lo) / plot.height;
    if (sx > sy) {
      const double grow = 0.5 * (sx * plot.height - (y.hi - y.lo));
      y.lo -= grow;
      y.hi += grow;
    } else {
      const double grow = 0.5 * (sy * plot.width - (x.hi - x.lo));
      x.lo -= grow;
      x.hi += grow;
    }
  }
  axes->x_lo = x.lo;
  axes->x_hi = x.hi;
  axes->y_lo = y.lo;
  axes->y_hi = y.hi;
  return true;
}

void Chart::DrawFrame(const Axes& axes, cv::Mat* image) const {
  const cv::Rect& plot = axes.plot;
  const double x_step = TickStep(axes.x_hi - axes.x_lo, 8);
  const double y_step = TickStep(axes.y_hi - axes.y_lo, 6);
  for (double t = std::ceil(axes.x_lo / x_step) * x_step; t <= axes.x_hi; t += x_step) {
    const int px = axes.ToPx({t, axes.y_lo}).x;
    cv::line(*image, {px, plot.y}, {px, plot.y + plot.height}, kGrid, 1);
    const std::string text = TickText(t, x_step);
    cv::putText(*image, text, {px - 4 * static_cast<int>(text.size()), plot.br().y + 16},
                kFont, kTextScale, kInk, 1, cv::LINE_AA);
  }
  for (double t = std::ceil(axes.y_lo / y_step) * y_step; t <= axes.y_hi; t += y_step) {
    const int py = axes.ToPx({axes.x_lo, t}).y;
    cv::line(*image, {plot.x, py}, {plot.x + plot.width, py}, kGrid, 1);
    const std::string text = TickText(t, y_step);
    cv::putText(*image, text, {plot.x - 8 - 8 * static_cast<int>(text.size()), py + 4},
                kFont, kTextScale, kInk, 1, cv::LINE_AA);
  }
  cv::rectangle(*image, plot, kInk, 1);
  cv::putText(*image, x_label_,
              {plot.x + plot.width / 2 - 4 * static_cast<int>(x_label_.size()),
               size_.height - 14},
              kFont, 0.5, kInk, 1, cv::LINE_AA);
  cv::putText(*image, y_label_, {12, 38}, kFont, 0.45, kInk, 1, cv::LINE_AA);
}

void Chart::DrawData(const Axes& axes, cv::Mat* image) const {
  const cv::Rect& plot = axes.plot;
  cv::Mat area = (*image)(plot);
  const cv::Point origin = plot.tl();
  for (const auto& [mx, colour] : markers_) {
    const int px = axes.ToPx({mx, axes.y_lo}).x - origin.x;
    cv::line(area, {px, 0}, {px, plot.height}, colour, 1);
  }
  for (const Series& s : series_) {
    if (s.line) {
      std::vector<cv::Point> run;
      const auto flush = [&] {
        if (run.size() >= 2) cv::polylines(area, run, false, s.rgb, s.size, cv::LINE_AA);
        run.clear();
      };
      for (const cv::Point2d& p : s.points) {
        if (!std::isfinite(p.y)) {
          flush();
          continue;
        }
        run.push_back(axes.ToPx(p) - origin);
      }
      flush();
    } else {
      for (const cv::Point2d& p : s.points) {
        if (std::isfinite(p.y))
          cv::circle(area, axes.ToPx(p) - origin, s.size, s.rgb, -1, cv::LINE_AA);
      }
    }
  }
}

// The legend goes in the plot corner whose box hides the fewest data pixels
// (top right on ties), so it never covers the end of a curve it could avoid.
void Chart::DrawLegend(const Axes& axes, cv::Mat* image) const {
  std::vector<const Series*> labelled;
  int text_width = 0;
  for (const Series& s : series_) {
    if (s.label.empty()) continue;
    labelled.push_back(&s);
    text_width = std::max(text_width,
                          cv::getTextSize(s.label, kFont, kTextScale, 1, nullptr).width);
  }
  if (labelled.empty()) return;
  const cv::Rect& plot = axes.plot;
  const cv::Mat area = (*image)(plot);
  constexpr int kRow = 18, kInset = 4, kSwatch = 36;
  const cv::Size box(text_width + kSwatch + 8,
                     kRow * static_cast<int>(labelled.size()) + 6);
  cv::Mat data_mask;  // pixels of the plot that are neither background nor grid
  {
    cv::Mat background, grid;
    cv::inRange(area, kPaper, kPaper, background);
    cv::inRange(area, kGrid, kGrid, grid);
    data_mask = ~(background | grid);
  }
  const int left = kInset, right = plot.width - kInset - box.width;
  const int top = kInset, bottom = plot.height - kInset - box.height;
  cv::Rect legend;
  int fewest = std::numeric_limits<int>::max();
  for (const cv::Point corner : {cv::Point(right, top), cv::Point(left, top),
                                 cv::Point(right, bottom), cv::Point(left, bottom)}) {
    const cv::Rect candidate =
        cv::Rect(corner, box) & cv::Rect(0, 0, plot.width, plot.height);
    const int hidden = cv::countNonZero(data_mask(candidate));
    if (hidden < fewest) {
      fewest = hidden;
      legend = candidate + plot.tl();
    }
  }
  cv::rectangle(*image, legend, kPaper, -1);
  for (size_t row = 0; row < labelled.size(); ++row) {
    const Series& s = *labelled[row];
    const cv::Point at(legend.x + kSwatch - 4,
                       legend.y + kRow * static_cast<int>(row + 1));
    if (s.line) {
      cv::line(*image, {at.x - 26, at.y - 4}, {at.x - 6, at.y - 4}, s.rgb, 2,
               cv::LINE_AA);
    } else {
      cv::circle(*image, {at.x - 16, at.y - 4}, 4, s.rgb, -1, cv::LINE_AA);
    }
    cv::putText(*image, s.label, at, kFont, kTextScale, kInk, 1, cv::LINE_AA);
  }
}

cv::Mat Chart::Render() const {
  cv::Mat image(size_, CV_8UC3, kPaper);
  cv::putText(image, title_, {12, 22}, kFont, 0.55, kInk, 1, cv::LINE_AA);
  Axes axes;
  axes.plot = cv::Rect(70, 44, size_.width - 90, size_.height - 100);
  if (!FitAxes(&axes)) {
    cv::putText(
        image, "no data",
        {axes.plot.x + axes.plot.width / 2 - 30, axes.plot.y + axes.plot.height / 2},
        kFont, 0.6, kInk, 1, cv::LINE_AA);
    return image;
  }
  DrawFrame(axes, &image);
  DrawData(axes, &image);
  DrawLegend(axes, &image);
  return image;
}

cv::Scalar SeriesColour(int i) {
  static const cv::Scalar kColours[] = {
      {31, 119, 180}, {214, 39, 40},   {44, 160, 44},   {255, 127, 14}, {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return kColours[static_cast<size_t>(i) % (sizeof(kColours) / sizeof(kColours[0]))];
}

}  // namespace ptisim::tools
