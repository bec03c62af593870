#include "slam/eval/success_rule.h"

#include <cmath>
#include <cstdio>

#include "slam/core/check.h"

namespace ptisim::slam {
namespace {

std::string Printf(const char* format, double a, double b) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), format, a, b);
  return buf;
}

}  // namespace

bool SuccessRule::Options::Check() const {
  return paper_ate_threshold_m > 0.0 && paper_scene_scale_m > 0.0 &&
         ate_threshold_m >= 0.0 && max_lost_tail_s >= 0.0;
}

SuccessRule::SuccessRule(const Options& options) : options_(options) {
  PTISIM_CHECK(options_.Check());
}

double SuccessRule::SceneScaleM(const std::vector<StampedPose>& truth) {
  if (truth.empty()) return 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const StampedPose& p : truth) centroid += p.world_from_cam.translation;
  centroid /= static_cast<double>(truth.size());
  double sum_sq = 0.0;
  for (const StampedPose& p : truth) {
    sum_sq += (p.world_from_cam.translation - centroid).squaredNorm();
  }
  return std::sqrt(sum_sq / static_cast<double>(truth.size()));
}

double SuccessRule::AteThresholdM(const std::vector<StampedPose>& truth) const {
  if (options_.ate_threshold_m > 0.0) return options_.ate_threshold_m;
  return options_.paper_ate_threshold_m * SceneScaleM(truth) /
         options_.paper_scene_scale_m;
}

RunVerdict SuccessRule::Judge(const std::vector<FrameTracking>& frames,
                              std::optional<double> ate_rmse_m,
                              const std::vector<StampedPose>& truth) const {
  RunVerdict v;
  v.ate_threshold_m = AteThresholdM(truth);
  v.scene_scale_m = options_.ate_threshold_m > 0.0 ? 0.0 : SceneScaleM(truth);
  // Section 4.6.1, first case: "the system state is lost and the relocation
  // fails", read as: tracking never comes back for the rest of the run.
  if (frames.empty()) {
    if (!truth.empty()) v.failure_t_ns = truth.front().t_ns;
    v.reason = "never initialised";
    return v;
  }
  int last_tracked = -1;
  for (int i = static_cast<int>(frames.size()) - 1; i >= 0 && last_tracked < 0; --i) {
    if (frames[i].tracked) last_tracked = i;
  }
  if (last_tracked < 0) {
    v.lost_tail_s = NsToSeconds(frames.back().t_ns - frames.front().t_ns);
    v.failure_t_ns = frames.front().t_ns;
    v.reason = "no frame tracked after initialisation";
    return v;
  }
  v.lost_tail_s = NsToSeconds(frames.back().t_ns - frames[last_tracked].t_ns);
  if (v.lost_tail_s > options_.max_lost_tail_s) {
    v.failure_t_ns = frames[last_tracked + 1].t_ns;
    v.reason =
        Printf("tracking lost for the last %.2f s without relocalisation (limit %.2f s)",
               v.lost_tail_s, options_.max_lost_tail_s);
    return v;
  }
  // Second case: "the RMSE is too large (more than 0.8 meters in this
  // paper)", scaled from the paper's scene to this one.
  if (!ate_rmse_m) {
    v.reason = "no ATE (no estimated pose matched the truth)";
    return v;
  }
  if (!(*ate_rmse_m <= v.ate_threshold_m)) {
    v.reason = Printf("ATE RMSE %.4f m exceeds the limit %.4f m", *ate_rmse_m,
                      v.ate_threshold_m);
    return v;
  }
  v.success = true;
  v.reason = Printf("tracked to the end; ATE RMSE %.4f m within the limit %.4f m",
                    *ate_rmse_m, v.ate_threshold_m);
  return v;
}

RunVerdict SuccessRule::Judge(const std::vector<FrameTracking>& frames,
                              const AteResult& ate,
                              const std::vector<StampedPose>& truth) const {
  RunVerdict v = Judge(
      frames, ate.ok() ? std::optional<double>(ate.resultant.rmse) : std::nullopt, truth);
  if (v.success || v.failure_t_ns || !ate.ok()) return v;
  // RMSE above the limit implies some pose above it.
  for (size_t i = 0; i < ate.per_pose_error_m.size() && !v.failure_t_ns; ++i) {
    if (ate.per_pose_error_m[i] > v.ate_threshold_m) v.failure_t_ns = ate.t_ns[i];
  }
  return v;
}

}  // namespace ptisim::slam
