#include "slam/eval/report.h"

#include <cstdio>
#include <cstring>

#include "slam/eval/paper_reference.h"

namespace ptisim::slam {
namespace {

constexpr const char* kHeader = "%-34s %9s %9s %9s %9s %9s %9s\n";
constexpr const char* kRow = "%-34s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f\n";

std::string Header() {
  char buf[256];
  std::snprintf(buf, sizeof(buf), kHeader, "", "RMSE", "Mean", "Median", "Max", "Min",
                "S.D.");
  return buf;
}

std::string Row(const std::string& label, const ErrorStats& s) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), kRow, label.c_str(), s.rmse, s.mean, s.median, s.max,
                s.min, s.sd);
  return buf;
}

std::string PaperRow(const paper::AteRow& r) {
  char buf[256];
  const std::string label = std::string("paper ") + r.method + " " + r.component;
  std::snprintf(buf, sizeof(buf), kRow, label.c_str(), r.rmse_m, r.mean_m, r.median_m,
                r.max_m, r.min_m, r.sd_m);
  return buf;
}

}  // namespace

std::string FormatAteTable(const AteResult& ate) {
  const std::string title = std::string("ATE (") + AlignmentName(ate.alignment) + ")";
  if (!ate.ok()) return title + ": no result: " + ate.failure + "\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s, metres: %d matched poses, scale %.6f\n",
                title.c_str(), ate.matched, ate.truth_from_estimate.scale);
  std::string out = buf + Header();
  out += Row("ours x", ate.x) + Row("ours y", ate.y) + Row("ours z", ate.z) +
         Row("ours resultant", ate.resultant);
  // The paper's rows in the same order; GPS-alignment only as the resultant.
  for (const char* component : {"x", "y", "z", "resultant"}) {
    for (const paper::AteRow& r : paper::kTable2) {
      if (std::strcmp(r.method, "PTI-SLAM") == 0 &&
          std::strcmp(r.component, component) == 0)
        out += PaperRow(r);
    }
  }
  for (const paper::AteRow& r : paper::kTable2) {
    if (std::strcmp(r.method, "GPS-alignment") == 0 &&
        std::strcmp(r.component, "resultant") == 0)
      out += PaperRow(r);
  }
  out +=
      "(paper rows: PTI-SLAM paper Table 2, a real flight about a miniature tower, "
      "not this trajectory)\n";
  return out;
}

std::string FormatGnssAteTable(const AteResult& gps, const AteResult& gps_alignment) {
  if (!gps.ok()) return "GNSS: no result: " + gps.failure + "\n";
  char buf[256];
  std::snprintf(
      buf, sizeof(buf),
      "Table 2, GPS rows (simulated receiver, antenna vs truth), metres: %d fixes\n",
      gps.matched);
  std::string out = buf + Header();
  for (const auto& [name, ate] : {std::pair<const char*, const AteResult&>{"GPS", gps},
                                  {"GPS-alignment", gps_alignment}}) {
    if (!ate.ok()) continue;
    out += Row(std::string("ours ") + name + " x", ate.x) +
           Row(std::string("ours ") + name + " y", ate.y) +
           Row(std::string("ours ") + name + " z", ate.z) +
           Row(std::string("ours ") + name + " resultant", ate.resultant);
  }
  for (const char* method : {"GPS", "GPS-alignment"}) {
    for (const char* component : {"x", "y", "z", "resultant"}) {
      for (const paper::AteRow& r : paper::kTable2) {
        if (std::strcmp(r.method, method) == 0 &&
            std::strcmp(r.component, component) == 0)
          out += PaperRow(r);
      }
    }
  }
  return out + "(paper rows: the airborne GPS of the paper's flight, Section 4.3)\n";
}

std::string FormatRpeTable(const RpeResult& rpe) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "RPE (%s) over %.3f s", AlignmentName(rpe.alignment),
                NsToSeconds(rpe.delta_ns));
  const std::string title = buf;
  if (!rpe.ok()) return title + ": no result: " + rpe.failure + "\n";
  std::snprintf(buf, sizeof(buf), "%s: %d pose pairs, scale %.6f\n", title.c_str(),
                rpe.pairs, rpe.scale);
  return buf + Header() + Row("translation (m)", rpe.translation_m) +
         Row("rotation (deg)", rpe.rotation_deg);
}

nlohmann::json ToJson(const ErrorStats& s, const std::string& unit) {
  return {
      {"rmse_" + unit, s.rmse}, {"mean_" + unit, s.mean}, {"median_" + unit, s.median},
      {"max_" + unit, s.max},   {"min_" + unit, s.min},   {"sd_" + unit, s.sd},
      {"count", s.count}};
}

nlohmann::json ToJson(const AteResult& ate) {
  nlohmann::json j;
  j["alignment"] = AlignmentName(ate.alignment);
  j["matched"] = ate.matched;
  if (!ate.ok()) {
    j["failure"] = ate.failure;
    return j;
  }
  j.update(ToJson(ate.resultant));
  j["x"] = ToJson(ate.x);
  j["y"] = ToJson(ate.y);
  j["z"] = ToJson(ate.z);
  const Sim3d& t = ate.truth_from_estimate;
  j["scale"] = t.scale;
  j["truth_from_estimate"] = {
      {"scale", t.scale},
      {"rotation_xyzw", {t.rotation.x(), t.rotation.y(), t.rotation.z(), t.rotation.w()}},
      {"translation_m", {t.translation.x(), t.translation.y(), t.translation.z()}}};
  return j;
}

nlohmann::json ToJson(const RpeResult& rpe) {
  nlohmann::json j;
  j["alignment"] = AlignmentName(rpe.alignment);
  j["delta_s"] = NsToSeconds(rpe.delta_ns);
  j["pairs"] = rpe.pairs;
  if (!rpe.ok()) {
    j["failure"] = rpe.failure;
    return j;
  }
  j["scale"] = rpe.scale;
  j["translation"] = ToJson(rpe.translation_m, "m");
  j["rotation"] = ToJson(rpe.rotation_deg, "deg");
  return j;
}

nlohmann::json ToJson(const RunVerdict& v) {
  nlohmann::json j = {{"success", v.success},
                      {"reason", v.reason},
                      {"ate_threshold_m", v.ate_threshold_m},
                      {"scene_scale_m", v.scene_scale_m},
                      {"lost_tail_s", v.lost_tail_s}};
  if (v.failure_t_ns) j["failure_t_s"] = NsToSeconds(*v.failure_t_ns);
  return j;
}

}  // namespace ptisim::slam
