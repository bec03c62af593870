#include "tools/ptisim/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "slam/core/image_io.h"
#include "slam/core/text_file.h"
#include "slam/core/time.h"
#include "tools/ptisim/chart.h"
#include "tools/ptisim/lighting_analysis.h"

namespace ptisim::tools {
namespace {

const cv::Scalar kTruthGrey(150, 150, 150);
const cv::Scalar kEstimateBlue(31, 119, 180);
const cv::Scalar kObjectRed(214, 39, 40);
const cv::Scalar kInsulatorBlack(20, 20, 20);
const cv::Scalar kEventOrange(255, 150, 40);

// Two of the three ENU coordinates of each point.
std::vector<cv::Point2d> Project(const std::vector<Eigen::Vector3d>& points, int a,
                                 int b) {
  std::vector<cv::Point2d> out;
  for (const Eigen::Vector3d& p : points) out.push_back({p[a], p[b]});
  return out;
}

std::string Number(const nlohmann::json& j, const char* key, double scale,
                   const char* format) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "-";
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), format, j[key].get<double>() * scale);
  return buffer;
}

}  // namespace

RunPlotInputs PlotInputs(const slam::System& system, const SemanticTruth& truth,
                         std::vector<sim::LightingRecord> light) {
  RunPlotInputs plots{
      truth.poses, system.FrameTrajectory(), truth.truth_from_slam, truth.insulators,
      {},          std::move(light)};
  if (system.semantic_enabled()) {
    for (const slam::ObjectSnapshot& o : system.Semantic().objects)
      plots.objects_slam.push_back(o.object.centroid_world);
  }
  return plots;
}

namespace {

// A run's positions for its plots, the estimate Sim(3)-aligned to the truth.
struct RunPlotPoints {
  std::vector<Eigen::Vector3d> truth, estimate, objects, insulators;
  std::vector<cv::Point2d> error_cm;  // (t since the first true pose, s; ATE, cm)
};

RunPlotPoints PlotPoints(const RunPlotInputs& in) {
  RunPlotPoints p;
  for (const slam::StampedPose& pose : in.truth)
    p.truth.push_back(pose.world_from_cam.translation);
  for (const slam::TruthObject& t : in.insulators) p.insulators.push_back(t.position);
  if (!in.truth_from_estimate) return p;
  std::map<slam::TimestampNs, Eigen::Vector3d> truth_at;
  for (const slam::StampedPose& pose : in.truth)
    truth_at[pose.t_ns] = pose.world_from_cam.translation;
  const slam::TimestampNs t0 = in.truth.empty() ? 0 : in.truth.front().t_ns;
  for (const slam::StampedPose& pose : in.estimate) {
    const Eigen::Vector3d e = *in.truth_from_estimate * pose.world_from_cam.translation;
    p.estimate.push_back(e);
    const auto t = truth_at.find(pose.t_ns);
    if (t != truth_at.end())
      p.error_cm.push_back(
          {slam::NsToSeconds(pose.t_ns - t0), 100.0 * (e - t->second).norm()});
  }
  for (const Eigen::Vector3d& o : in.objects_slam)
    p.objects.push_back(*in.truth_from_estimate * o);
  return p;
}

// trajectory_top.png (east, north) and trajectory_side.png (east, up).
void WriteTrajectoryViews(const std::string& dir, const RunPlotPoints& p) {
  const struct {
    const char* file;
    const char* title;
    const char* y_label;
    int b;
  } views[] = {{"trajectory_top.png", "Trajectory, top view (Sim(3)-aligned estimate)",
                "north, m", 1},
               {"trajectory_side.png", "Trajectory, side view (Sim(3)-aligned estimate)",
                "up, m", 2}};
  for (const auto& v : views) {
    Chart chart(v.title, "east, m", v.y_label);
    chart.EqualAspect();
    chart.Line(Project(p.truth, 0, v.b), kTruthGrey, "truth", 3);
    chart.Line(Project(p.estimate, 0, v.b), kEstimateBlue, "estimate", 1);
    chart.Points(Project(p.insulators, 0, v.b), kInsulatorBlack, "insulators (truth)", 4);
    chart.Points(Project(p.objects, 0, v.b), kObjectRed, "mapped objects", 3);
    slam::WriteImage(dir + "/" + v.file, chart.Render());
  }
}

// ate_over_time.png, with the lighting steps marked.
void WriteAteOverTime(const std::string& dir, const RunPlotPoints& p,
                      const std::vector<sim::LightingRecord>& light) {
  Chart ate("ATE over time (Sim(3)-aligned; orange lines: light steps)", "t, s",
            "position error, cm");
  ate.YFromZero();
  ate.Line(p.error_cm, kEstimateBlue, "error", 1);
  const std::vector<double> events = LightingEvents(light);
  for (double t : events) ate.Marker(t, kEventOrange);
  if (!events.empty())
    ate.Points({}, kEventOrange, std::to_string(events.size()) + " light steps");
  slam::WriteImage(dir + "/ate_over_time.png", ate.Render());
}

// object_error.png: the error per batch, one colour per mapped object.
void WriteObjectErrorPlot(const std::string& dir, const nlohmann::json& objects_json) {
  std::map<int, std::vector<cv::Point2d>> by_object;
  for (const nlohmann::json& row : objects_json["factors"]["rows"])
    by_object[row.value("object", 0)].push_back(
        {row.value("t_s", 0.0), 100.0 * row.value("location_error_m", 0.0)});
  Chart chart("Object error per batch (single-batch centroids against the truth)",
              "reference keyframe t, s", "error, cm");
  chart.YFromZero();
  int i = 0;
  for (const auto& [id, points] : by_object)
    chart.Points(points, SeriesColour(i++), "object " + std::to_string(id), 4);
  slam::WriteImage(dir + "/object_error.png", chart.Render());
}

// report.md's rows on the object map and geo-positioning.
std::string ObjectRows(const nlohmann::json& objects_json, const nlohmann::json& g) {
  std::string md = "| objects mapped / visible | " +
                   std::to_string(objects_json.value("mapped_visible", 0)) + " of " +
                   std::to_string(objects_json.value("truth_visible", 0)) + ", " +
                   std::to_string(objects_json.value("duplicates", 0)) + " duplicates, " +
                   std::to_string(objects_json.value("ghosts", 0)) + " ghosts |\n";
  md += "| fused object error RMSE | " + Number(objects_json, "rmse_m", 100, "%.2f cm") +
        " |\n";
  md += std::string("| automatic association | ") +
        (g.value("association_correct", false) ? "right" : "wrong or incomplete") +
        (g.contains("association_chosen_by") ? " (chosen by the GNSS fixes)" : "") +
        " |\n";
  md += "| geo error RMSE / max, online | " + Number(g, "rmse_m", 100, "%.2f cm") +
        " / " + Number(g, "max_m", 100, "%.2f cm") +
        " (from t = " + Number(g, "first_t_s", 1, "%.1f s") + ") |\n";
  const nlohmann::json& final_geo = g.value("final", nlohmann::json::object());
  md += "| geo error RMSE / max, final transform | " +
        Number(final_geo, "rmse_m", 100, "%.2f cm") + " / " +
        Number(final_geo, "max_m", 100, "%.2f cm") + " |\n";
  return md;
}

// report.md: the headline numbers and the plots.
std::string RunReportMarkdown(const nlohmann::json& report) {
  const nlohmann::json& c = report.value("configuration", nlohmann::json::object());
  const nlohmann::json& t = report.value("tracking", nlohmann::json::object());
  const nlohmann::json ate_json =
      report.contains("ate") ? report["ate"].value("sim3", nlohmann::json::object())
                             : nlohmann::json::object();
  const nlohmann::json& objects_json = report.value("objects", nlohmann::json::object());
  std::string md = "# PTI-Sim run report\n\n";
  md += "plan `" + c.value("plan", std::string("-")) + "`, lighting `" +
        c.value("lighting", std::string("-")) + "`, seed " +
        std::to_string(c.value("seed", 0)) + ", mode " +
        c.value("mode", std::string("-")) + "\n\n";
  md += "| figure | value |\n|---|---|\n";
  md += "| frames tracked / lost | " + std::to_string(t.value("tracked_frames", 0)) +
        " of " + std::to_string(t.value("frames", 0)) + " / " +
        std::to_string(t.value("lost_frames", 0)) + " |\n";
  md += "| ATE RMSE (Sim(3)) | " + Number(ate_json, "rmse_m", 100, "%.2f cm") + " (max " +
        Number(ate_json, "max_m", 100, "%.2f cm") + ") |\n";
  const nlohmann::json& success = report.value("success", nlohmann::json::object());
  md +=
      "| verdict (Section 4.6.1) | " + success.value("reason", std::string("-")) + " |\n";
  if (success.contains("light"))
    md +=
        "| light before the failure | " + FailureLightSummary(success["light"]) + " |\n";
  md +=
      "| loops closed | " +
      std::to_string(report.value("loops", nlohmann::json::object()).value("closed", 0)) +
      " |\n";
  if (objects_json.contains("count"))
    md += ObjectRows(objects_json, report.value("geo", nlohmann::json::object()));
  const nlohmann::json& timing = report.value("timing", nlohmann::json::object());
  md +=
      "| track median | " +
      Number(timing.value("track_ms", nlohmann::json::object()), "median", 1, "%.1f ms") +
      " |\n";
  md +=
      "\n![top view](trajectory_top.png)\n![side view](trajectory_side.png)\n"
      "![ATE over time](ate_over_time.png)\n";
  if (objects_json.contains("factors"))
    md += "![object error per batch](object_error.png)\n";
  return md;
}

}  // namespace

void WriteRunReport(const std::string& dir, const nlohmann::json& report,
                    const RunPlotInputs& in) {
  const RunPlotPoints points = PlotPoints(in);
  WriteTrajectoryViews(dir, points);
  WriteAteOverTime(dir, points, in.light);
  const nlohmann::json& objects_json = report.value("objects", nlohmann::json::object());
  if (objects_json.contains("factors")) WriteObjectErrorPlot(dir, objects_json);
  slam::WriteTextFile(dir + "/report.md", RunReportMarkdown(report));
}

void WriteSweepReport(const std::string& dir, const MergeInput& input,
                      const std::vector<CellSummary>& cells, const std::string& summary) {
  std::string md =
      std::string("# PTI-Sim ") + input.kind + " report\n\n" + summary + "\n";
  if (input.kind == "campaign") {
    // Every scenario as a point: how much of the flight it covers, how well.
    Chart chart("ATE RMSE against coverage, one point per scenario",
                "coverage (frames with a pose / all), %", "ATE RMSE, cm");
    chart.YFromZero();
    std::vector<cv::Point2d> points;
    for (const JobResult& r : input.results) {
      const auto coverage = ReportNumber(r.report, "tracking.coverage");
      const auto ate = ReportNumber(r.report, "ate.sim3.rmse_m");
      if (coverage && ate) points.push_back({100.0 * *coverage, 100.0 * *ate});
    }
    chart.Points(points, SeriesColour(0), "scenario", 5);
    slam::WriteImage(dir + "/campaign_ate_coverage.png", chart.Render());
    md += "![ATE against coverage](campaign_ate_coverage.png)\n";
  } else if (input.kind == "stress") {
    // ATE of every run, one column per scenario.
    std::map<std::string, int> column;
    for (const CellSummary& c : cells)
      column.emplace(c.cell, static_cast<int>(column.size()));
    Chart chart("ATE RMSE per run (x: scenario, in the table's order)", "scenario",
                "ATE RMSE, cm");
    chart.YFromZero();
    int i = 0;
    for (const auto& [cell, x] : column) {
      std::vector<cv::Point2d> points;
      for (const JobResult& r : input.results) {
        if (r.cell != cell || !r.report.contains("ate")) continue;
        const nlohmann::json& a = r.report["ate"].value("sim3", nlohmann::json::object());
        if (a.contains("rmse_m"))
          points.push_back({x + 1.0, 100.0 * a["rmse_m"].get<double>()});
      }
      chart.Points(points, SeriesColour(i++), std::to_string(x + 1) + ": " + cell, 5);
    }
    slam::WriteImage(dir + "/stress_ate.png", chart.Render());
    md += "![ATE per run](stress_ate.png)\n";
  } else {
    // Error and time against N, one line per value of the other axes.
    std::map<std::string, std::vector<const CellSummary*>> lines;
    for (const CellSummary& c : cells) {
      std::string rest;
      bool has_window = false;
      for (const auto& [axis, value] : c.point) {
        if (axis == "slam.semantic.window") {
          has_window = true;
        } else {
          rest += (rest.empty() ? "" : " ") + axis + "=" + value;
        }
      }
      if (has_window) lines[rest.empty() ? "all" : rest].push_back(&c);
    }
    if (!lines.empty()) {
      Chart error("Fused object error against the window size N (mean over seeds)",
                  "window N (keyframes)", "object error RMSE, cm");
      Chart time("Semantic batch time against N (median); dots: batch period",
                 "window N (keyframes)", "ms");
      error.YFromZero();
      time.YFromZero();
      int i = 0;
      for (const auto& [rest, members] : lines) {
        std::vector<cv::Point2d> e, b, period;
        for (const CellSummary* c : members) {
          double n = 0;
          for (const auto& [axis, value] : c->point)
            if (axis == "slam.semantic.window") n = std::atof(value.c_str());
          if (c->object_rmse_m >= 0) e.push_back({n, 100.0 * c->object_rmse_m});
          if (c->batch_ms >= 0) b.push_back({n, c->batch_ms});
          if (c->batch_period_s >= 0) period.push_back({n, 1000.0 * c->batch_period_s});
        }
        const auto by_n = [](const cv::Point2d& a, const cv::Point2d& b2) {
          return a.x < b2.x;
        };
        std::sort(e.begin(), e.end(), by_n);
        std::sort(b.begin(), b.end(), by_n);
        std::sort(period.begin(), period.end(), by_n);
        error.Line(e, SeriesColour(i), rest, 2);
        error.Points(e, SeriesColour(i), "", 4);
        time.Line(b, SeriesColour(i), rest + " batch", 2);
        time.Points(period, SeriesColour(i), rest + " batch period", 3);
        ++i;
      }
      slam::WriteImage(dir + "/sweep_error.png", error.Render());
      slam::WriteImage(dir + "/sweep_time.png", time.Render());
      md += "![error against N](sweep_error.png)\n![time against N](sweep_time.png)\n";
    }
  }
  slam::WriteTextFile(dir + "/report.md", md);
}

}  // namespace ptisim::tools
