#include "tools/ptisim/slam_results.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "slam/core/json_text.h"
#include "slam/core/text_file.h"
#include "slam/eval/report.h"
#include "slam/eval/success_rule.h"
#include "slam/eval/trajectory_error.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/lighting_analysis.h"

namespace ptisim::tools {

nlohmann::json TimingJson(const std::vector<double>& ms) {
  if (ms.empty()) return nlohmann::json{{"count", 0}};
  const slam::ErrorStats s = slam::Summarize(ms);
  return nlohmann::json{{"count", s.count}, {"median", s.median}, {"mean", s.mean},
                        {"min", s.min},     {"max", s.max},       {"sd", s.sd}};
}

nlohmann::json ScoreGnss(const std::vector<slam::GnssFix>& fixes,
                         const Eigen::Vector3d& lever_arm,
                         const std::vector<slam::StampedPose>& truth,
                         std::string* table) {
  std::vector<slam::StampedPose> raw;
  for (const slam::GnssFix& f : fixes) {
    raw.push_back(
        {f.t_ns, slam::Rigid3d(Eigen::Quaterniond::Identity(), f.enu_m - lever_arm)});
  }
  const slam::AteResult gps = slam::ComputeAte(raw, truth, slam::Alignment::kNone);
  std::vector<slam::StampedPose> aligned = raw;
  if (!raw.empty() && !truth.empty() && raw.front().t_ns == truth.front().t_ns) {
    const Eigen::Vector3d shift =
        truth.front().world_from_cam.translation - raw.front().world_from_cam.translation;
    for (slam::StampedPose& p : aligned) p.world_from_cam.translation += shift;
  }
  const slam::AteResult gps_alignment =
      slam::ComputeAte(aligned, truth, slam::Alignment::kNone);
  *table = slam::FormatGnssAteTable(gps, gps_alignment);
  return {{"fixes", fixes.size()},
          {"gps", slam::ToJson(gps)},
          {"gps_alignment", slam::ToJson(gps_alignment)}};
}

namespace {

std::string TrackingCsv(const slam::System& system) {
  std::string text = "frame,t_ns,state,relocalised,inliers,track_ms,extract_ms\n";
  char line[160];
  for (const slam::FrameRecord& f : system.frames()) {
    std::snprintf(line, sizeof(line), "%llu,%lld,%s,%d,%d,%.3f,%.3f\n",
                  static_cast<unsigned long long>(f.frame_index),
                  static_cast<long long>(f.t_ns), slam::TrackingStateName(f.state),
                  f.relocalised ? 1 : 0, f.inliers, f.track_ms, f.extract_ms);
    text += line;
  }
  return text;
}

// Drift reported around the first loop closure: the online poses (as tracked)
// of the frames before it against the final poses of the same frames.
nlohmann::json LoopDrift(const slam::System& system,
                         const std::vector<slam::StampedPose>& truth) {
  std::vector<slam::StampedPose> online_before, final_before;
  const std::vector<slam::StampedPose> final_poses = system.FrameTrajectory();
  int64_t closure_t = -1;
  for (const slam::FrameRecord& f : system.frames()) {
    if (f.loops_closed_before > 0) {
      closure_t = f.t_ns;
      break;
    }
  }
  if (closure_t < 0) return nlohmann::json{};
  for (const slam::StampedPose& p : system.OnlineTrajectory()) {
    if (p.t_ns < closure_t) online_before.push_back(p);
  }
  for (const slam::StampedPose& p : final_poses) {
    if (p.t_ns < closure_t) final_before.push_back(p);
  }
  const slam::AteResult before =
      slam::ComputeAte(online_before, truth, slam::Alignment::kSim3);
  const slam::AteResult after =
      slam::ComputeAte(final_before, truth, slam::Alignment::kSim3);
  nlohmann::json j;
  j["first_closure_t_s"] = slam::NsToSeconds(closure_t);
  if (before.ok()) j["drift_before_rmse_m"] = before.resultant.rmse;
  if (after.ok()) j["drift_after_rmse_m"] = after.resultant.rmse;
  return j;
}

}  // namespace

std::shared_ptr<const slam::Vocabulary> LoadVocabulary(const std::string& path) {
  const std::string resolved =
      ResolveDataPath(path.empty() ? "assets/vocabulary/orb_vocabulary.bin" : path);
  return std::make_shared<const slam::Vocabulary>(slam::Vocabulary::Load(resolved));
}

nlohmann::json WriteSlamResults(const slam::System& system, const std::string& dir,
                                const std::vector<slam::StampedPose>& truth,
                                nlohmann::json configuration) {
  const std::vector<slam::StampedPose> frames = system.FrameTrajectory();
  slam::WriteTumTrajectory(dir + "/trajectory.txt", frames);
  slam::WriteTumTrajectory(dir + "/keyframes.txt", system.KeyframeTrajectory());
  slam::WriteTumTrajectory(dir + "/trajectory_online.txt", system.OnlineTrajectory());
  slam::WriteTextFile(dir + "/tracking.csv", TrackingCsv(system));
  system.WriteMapPly(dir + "/map_points.ply");

  const slam::SystemStats stats = system.Stats();
  // Initialisation: the first frame tracked, counted from the first frame given.
  const std::vector<slam::FrameRecord>& records = system.frames();
  const auto first_ok = std::find_if(
      records.begin(), records.end(),
      [](const slam::FrameRecord& f) { return f.state == slam::TrackingState::kOk; });
  const int init_frames =
      first_ok == records.end() ? -1 : static_cast<int>(first_ok - records.begin());
  nlohmann::json init_t_s;  // null: never
  if (init_frames >= 0)
    init_t_s = slam::NsToSeconds(first_ok->t_ns - records.front().t_ns);
  nlohmann::json report;
  report["configuration"] = std::move(configuration);
  report["tracking"] = {
      {"frames", stats.frames},
      {"tracked_frames", static_cast<int>(frames.size())},
      {"coverage",
       stats.frames > 0 ? static_cast<double>(frames.size()) / stats.frames : 0.0},
      {"init_frames", init_frames},  // -1: never
      {"init_t_s", init_t_s},
      {"lost_frames", stats.lost_frames},
      {"relocalisations", stats.relocalisations},
      {"resets", stats.resets},
      {"keyframes", stats.keyframes},
      {"map_points", stats.points}};
  report["mapping"] = {{"scale_anchored_bas", stats.scale_anchored_bas}};
  report["atlas"] = {{"maps", static_cast<int>(stats.maps.size())},
                     {"merges", stats.merges},
                     {"final_map", stats.final_map},
                     {"per_map", nlohmann::json::array()},
                     {"merge_events", nlohmann::json::array()}};
  for (const slam::AtlasMapSummary& m : stats.maps) {
    report["atlas"]["per_map"].push_back({{"map", m.serial},
                                          {"tracked_frames", m.tracked_frames},
                                          {"merged_into", m.merged_into},
                                          {"in_final_map", m.final}});
  }
  for (const slam::LoopCloser::Result& r : stats.map_merges) {
    report["atlas"]["merge_events"].push_back({{"t_s", slam::NsToSeconds(r.t_ns)},
                                               {"map", r.merged_map},
                                               {"keyframe", r.keyframe},
                                               {"with_keyframe", r.loop_keyframe},
                                               {"matches", r.loop_matches},
                                               {"scale", r.scale}});
  }
  report["loops"] = {{"closed", stats.loops_closed},
                     {"closures", nlohmann::json::array()}};
  for (const slam::LoopCloser::Result& r : stats.loop_closures) {
    report["loops"]["closures"].push_back({{"t_s", slam::NsToSeconds(r.t_ns)},
                                           {"keyframe", r.keyframe},
                                           {"loop_keyframe", r.loop_keyframe},
                                           {"matches", r.loop_matches},
                                           {"scale", r.scale},
                                           {"scale_held", r.scale_held}});
  }
  report["timing"] = {{"track_ms", TimingJson(stats.track_ms)},
                      {"extract_ms", TimingJson(stats.extract_ms)},
                      {"mapping_ms", TimingJson(stats.mapping_ms)},
                      {"local_ba_ms", TimingJson(stats.local_ba_ms)},
                      {"loop_ms", TimingJson(stats.loop_ms)}};
  if (!truth.empty()) {
    const slam::AteResult ate = slam::ComputeAte(frames, truth, slam::Alignment::kSim3);
    report["ate"]["sim3"] = slam::ToJson(ate);
    const slam::AteResult ate_se3 =
        slam::ComputeAte(frames, truth, slam::Alignment::kSe3);
    if (ate_se3.ok()) report["ate"]["se3"] = slam::ToJson(ate_se3);
    const slam::RpeResult rpe =
        slam::ComputeRpe(frames, truth, 1'000'000'000, slam::Alignment::kSim3);
    if (rpe.ok()) report["rpe_1s"] = slam::ToJson(rpe);
    // From initialisation on.
    std::vector<slam::FrameTracking> tracking;
    for (auto f = first_ok; f != records.end(); ++f)
      tracking.push_back({f->t_ns, f->state == slam::TrackingState::kOk});
    const slam::SuccessRule rule{slam::SuccessRule::Options{}};
    const slam::RunVerdict verdict = rule.Judge(tracking, ate, truth);
    report["success"] = slam::ToJson(verdict);
    const nlohmann::json drift = LoopDrift(system, truth);
    if (!drift.is_null()) report["loops"].update(drift);
    report["ate_table"] =
        ate.ok() ? slam::FormatAteTable(ate) : "ATE: " + ate.failure + "\n";
  }
  slam::WriteTextFile(dir + "/report.json", slam::JsonText(report));
  return report;
}

void PrintSlamSummary(const nlohmann::json& report, const std::string& ate_table) {
  const auto& t = report["tracking"];
  std::printf(
      "tracking: %d frames, %d tracked, %d lost, %d relocalisations, %d resets; "
      "%d keyframes, %d map points; loops closed: %d\n",
      t["frames"].get<int>(), t["tracked_frames"].get<int>(), t["lost_frames"].get<int>(),
      t["relocalisations"].get<int>(), t["resets"].get<int>(), t["keyframes"].get<int>(),
      t["map_points"].get<int>(), report["loops"]["closed"].get<int>());
  const auto& atlas = report["atlas"];
  if (atlas["maps"].get<int>() > 1) {
    std::printf("atlas: %d maps, %d merged; the outputs come from map %d:",
                atlas["maps"].get<int>(), atlas["merges"].get<int>(),
                atlas["final_map"].get<int>());
    for (const auto& m : atlas["per_map"])
      std::printf(" map %d %d frames%s", m["map"].get<int>(),
                  m["tracked_frames"].get<int>(),
                  m["in_final_map"].get<bool>() ? " (in it)" : "");
    std::printf("\n");
  }
  for (const auto& c : report["loops"]["closures"]) {
    std::printf("loop: at %.2f s keyframe %d with %d, %d matches, Sim(3) scale %.4f%s\n",
                c["t_s"].get<double>(), c["keyframe"].get<int>(),
                c["loop_keyframe"].get<int>(), c["matches"].get<int>(),
                c["scale"].get<double>(),
                c["scale_held"].get<bool>() ? " (held: unobservable)" : "");
  }
  const auto& track = report["timing"]["track_ms"];
  if (track.contains("median")) {
    std::printf(
        "timing: track median %.1f ms (max %.1f), ORB extraction median %.1f ms\n",
        track["median"].get<double>(), track["max"].get<double>(),
        report["timing"]["extract_ms"].value("median", 0.0));
  }
  if (report["loops"].contains("drift_before_rmse_m")) {
    std::printf(
        "loop: drift before the first closure %.4f m RMSE (online), %.4f m after "
        "correction\n",
        report["loops"]["drift_before_rmse_m"].get<double>(),
        report["loops"].value("drift_after_rmse_m", -1.0));
  }
  if (!ate_table.empty()) std::printf("%s", ate_table.c_str());
  if (report.contains("success")) {
    std::printf("verdict (Section 4.6.1): %s\n",
                report["success"].value("reason", "").c_str());
    if (report["success"].contains("light")) {
      std::printf("light before the failure: %s\n",
                  FailureLightSummary(report["success"]["light"]).c_str());
    }
  }
}

}  // namespace ptisim::tools
