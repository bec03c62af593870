#include "tools/ptisim/run_report.h"

#include <unistd.h>

#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/image_io.h"
#include "slam/core/text_file.h"
#include "tools/ptisim/chart.h"

namespace ptisim::tools {
namespace {
namespace fs = std::filesystem;

// Pixels of exactly `rgb` in `image`.
int CountColour(const cv::Mat& image, cv::Scalar rgb) {
  cv::Mat mask;
  cv::inRange(image, rgb, rgb, mask);
  return cv::countNonZero(mask);
}

TEST(Chart, DrawsItsSeriesInTheirColoursAndSaysWhenEmpty) {
  Chart chart("t", "x", "y", {400, 300});
  chart.Line({{0, 0}, {1, 1}, {2, 0.5}}, {200, 0, 0}, "line");
  chart.Points({{1, 0.2}}, {0, 0, 200}, "dot", 5);
  const cv::Mat image = chart.Render();
  ASSERT_EQ(image.size(), cv::Size(400, 300));
  ASSERT_EQ(image.type(), CV_8UC3);
  EXPECT_GT(CountColour(image, {200, 0, 0}), 50);
  EXPECT_GT(CountColour(image, {0, 0, 200}), 40);

  Chart empty("t", "x", "y", {400, 300});
  const cv::Mat blank = empty.Render();
  EXPECT_EQ(CountColour(blank, {200, 0, 0}), 0);
  // Only the title and the "no data" text are drawn.
  EXPECT_GT(CountColour(blank, {255, 255, 255}), 400 * 300 * 9 / 10);
}

TEST(Chart, PlacesTheLegendWhereItHidesNoData) {
  // A curve rising to the top right corner, where the legend used to go.
  const std::vector<cv::Point2d> rising = {{0, 0}, {1, 0.2}, {2, 0.6}, {3, 1.5}};
  const cv::Scalar colour(200, 0, 0);
  Chart bare("t", "x", "y", {400, 300});
  bare.Line(rising, colour, "");
  Chart labelled("t", "x", "y", {400, 300});
  labelled.Line(rising, colour, "rising curve");
  cv::Mat bare_line, labelled_line;
  cv::inRange(bare.Render(), colour, colour, bare_line);
  cv::inRange(labelled.Render(), colour, colour, labelled_line);
  ASSERT_GT(cv::countNonZero(bare_line), 100);
  // Every pixel of the curve is still drawn once the legend is added.
  EXPECT_EQ(cv::countNonZero(bare_line & ~labelled_line), 0);
  // And the legend's own swatch adds pixels of the colour.
  EXPECT_GT(cv::countNonZero(labelled_line & ~bare_line), 10);
}

TEST(WriteRunReport, WritesNonEmptyPlotsAndTheMarkdownThatShowsThem) {
  const std::string dir =
      (fs::temp_directory_path() / ("ptisim_run_report_" + std::to_string(::getpid())))
          .string();
  fs::create_directories(dir);
  RunPlotInputs in;
  for (int k = 0; k < 100; ++k) {
    const double a = 0.06 * k;
    slam::StampedPose p;
    p.t_ns = k * 50'000'000LL;
    p.world_from_cam.translation = {3 * std::cos(a), 3 * std::sin(a), 1.5};
    in.truth.push_back(p);
    p.world_from_cam.translation *= 0.5;  // the estimate at half scale
    in.estimate.push_back(p);
  }
  in.truth_from_estimate =
      slam::Sim3d(2.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  in.insulators = {{3, "a", "insulator", {0, 0, 1}}};
  in.objects_slam = {{0, 0, 0.5}};
  nlohmann::json report;
  report["objects"]["count"] = 1;
  report["objects"]["factors"]["rows"] = {
      {{"t_s", 1.0}, {"object", 1}, {"location_error_m", 0.05}}};
  WriteRunReport(dir, report, in);
  for (const char* f : {"trajectory_top.png", "trajectory_side.png", "ate_over_time.png",
                        "object_error.png"}) {
    const cv::Mat image = slam::ReadImage(dir + "/" + f);
    EXPECT_EQ(image.cols, 800) << f;
    // More than the frame: the series are drawn.
    EXPECT_GT(image.total() - CountColour(image, {255, 255, 255}), 2000u) << f;
  }
  const std::string md = slam::ReadTextFile(dir + "/report.md");
  EXPECT_NE(md.find("![top view](trajectory_top.png)"), std::string::npos);
  EXPECT_NE(md.find("![object error per batch](object_error.png)"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ptisim::tools
