#include "slam/geo/gnss_prior.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "slam/core/check.h"

namespace ptisim::slam {

bool GnssPriorOptions::Check() const {
  return min_fixes >= 3 && max_fix_gap_s > 0.0 && max_rms_m > 0.0 && margin_m > 0.0;
}

void GnssLog::Add(const GnssFix& fix) {
  std::lock_guard<std::mutex> lock(mutex_);
  PTISIM_CHECK(fixes_.empty() || fix.t_ns > fixes_.back().t_ns);
  fixes_.push_back(fix);
}

std::vector<GnssFix> GnssLog::Until(TimestampNs t_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto end =
      std::upper_bound(fixes_.begin(), fixes_.end(), t_ns,
                       [](TimestampNs t, const GnssFix& f) { return t < f.t_ns; });
  return {fixes_.begin(), end};
}

bool GnssLog::empty() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fixes_.empty();
}

namespace {

// The fix interpolated at `t_ns` from those bracketing it, when they are at
// most `max_gap_ns` apart.
bool FixAt(const std::vector<GnssFix>& fixes, TimestampNs t_ns, TimestampNs max_gap_ns,
           Eigen::Vector3d* enu_m) {
  const auto after =
      std::lower_bound(fixes.begin(), fixes.end(), t_ns,
                       [](const GnssFix& f, TimestampNs t) { return f.t_ns < t; });
  if (after == fixes.end()) return false;
  if (after->t_ns == t_ns) {
    *enu_m = after->enu_m;
    return true;
  }
  if (after == fixes.begin()) return false;
  const GnssFix& before = *(after - 1);
  const TimestampNs gap = after->t_ns - before.t_ns;
  if (gap > max_gap_ns) return false;
  const double w = static_cast<double>(t_ns - before.t_ns) / static_cast<double>(gap);
  *enu_m = (1.0 - w) * before.enu_m + w * after->enu_m;
  return true;
}

}  // namespace

double TrackDisagreement(const Sim3d& enu_from_slam, const GnssEvidence& evidence,
                         const GnssPriorOptions& options, int* used) {
  const TimestampNs max_gap_ns = SecondsToNs(options.max_fix_gap_s);
  std::vector<Eigen::Vector3d> differences;
  for (const StampedPoint& c : evidence.camera_world) {
    Eigen::Vector3d fix;
    if (FixAt(evidence.fixes, c.t_ns, max_gap_ns, &fix))
      differences.push_back(fix - enu_from_slam * c.p);
  }
  if (used != nullptr) *used = static_cast<int>(differences.size());
  if (static_cast<int>(differences.size()) < options.min_fixes) return -1.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& d : differences) mean += d;
  mean /= static_cast<double>(differences.size());
  double sq = 0.0;
  for (const Eigen::Vector3d& d : differences) sq += (d - mean).squaredNorm();
  return std::sqrt(sq / static_cast<double>(differences.size()));
}

bool IsSurveySymmetry(const Sim3d& first_enu_from_slam, const Sim3d& second_enu_from_slam,
                      const std::vector<Eigen::Vector3d>& survey_enu,
                      double tolerance_m) {
  const Sim3d motion = second_enu_from_slam * first_enu_from_slam.Inverse();
  std::vector<bool> taken(survey_enu.size(), false);
  for (const Eigen::Vector3d& p : survey_enu) {
    const Eigen::Vector3d moved = motion * p;
    int nearest = -1;
    double nearest_m = tolerance_m;
    for (size_t q = 0; q < survey_enu.size(); ++q) {
      const double d = (moved - survey_enu[q]).norm();
      if (!taken[q] && d <= nearest_m) {
        nearest = static_cast<int>(q);
        nearest_m = d;
      }
    }
    if (nearest < 0) return false;
    taken[nearest] = true;
  }
  return true;
}

bool ResolveWithGnss(ObjectMatch* match, const GnssEvidence& evidence,
                     const std::vector<Eigen::Vector3d>& survey_enu, double tolerance_m,
                     const GnssPriorOptions& options) {
  PTISIM_CHECK(options.Check());
  if (!match->ambiguous || match->rivals.empty()) return false;
  for (const ObjectHypothesis& rival : match->rivals) {
    if (!IsSurveySymmetry(match->enu_from_slam, rival.enu_from_slam, survey_enu,
                          tolerance_m)) {
      match->reason +=
          "; GNSS not asked: a rival is no symmetry of the survey, so more mapped "
          "objects can decide";
      return false;
    }
  }
  // Hypothesis 0 is the match's own, then the rivals in order.
  std::vector<ObjectHypothesis> hypotheses = {*match};
  hypotheses.insert(hypotheses.end(), match->rivals.begin(), match->rivals.end());
  std::vector<double> rms;
  int used = 0;
  for (const ObjectHypothesis& h : hypotheses)
    rms.push_back(TrackDisagreement(h.enu_from_slam, evidence, options, &used));
  if (rms[0] < 0.0) {
    match->reason += "; GNSS cannot choose yet: " + std::to_string(used) +
                     " camera positions with a fix, " +
                     std::to_string(options.min_fixes) + " needed";
    return false;
  }
  const size_t best = std::min_element(rms.begin(), rms.end()) - rms.begin();
  double runner_up = HUGE_VAL;
  for (size_t h = 0; h < rms.size(); ++h)
    if (h != best) runner_up = std::min(runner_up, rms[h]);
  char text[200];
  std::snprintf(text, sizeof(text),
                "GNSS: the track is %.2f m RMS from %d fixes (offset removed), the "
                "next hypothesis' %.2f m",
                rms[best], used, runner_up);
  if (rms[best] > options.max_rms_m || runner_up - rms[best] < options.margin_m) {
    match->reason += std::string("; ") + text + ": GNSS cannot choose";
    return false;
  }
  ObjectMatch chosen;
  static_cast<ObjectHypothesis&>(chosen) = hypotheses[best];
  for (size_t h = 0; h < hypotheses.size(); ++h)
    if (h != best) chosen.rivals.push_back(hypotheses[h]);
  chosen.chosen_by = text;
  *match = std::move(chosen);
  return true;
}

}  // namespace ptisim::slam
