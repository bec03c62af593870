#include "slam/geo/gnss_prior.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "slam/core/check.h"

namespace ptisim::slam {

bool GnssPriorOptions::Check() const {
  return min_fixes >= 3 && max_fix_gap_s > 0.0 && max_rms_m > 0.0 && margin_m > 0.0 &&
         max_offset_sigmas > 0.0 && max_lever_arm_m >= 0.0;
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
           GnssFix* fix) {
  const auto after =
      std::lower_bound(fixes.begin(), fixes.end(), t_ns,
                       [](const GnssFix& f, TimestampNs t) { return f.t_ns < t; });
  if (after == fixes.end()) return false;
  if (after->t_ns == t_ns) {
    *fix = *after;
    return true;
  }
  if (after == fixes.begin()) return false;
  const GnssFix& before = *(after - 1);
  const TimestampNs gap = after->t_ns - before.t_ns;
  if (gap > max_gap_ns) return false;
  const double w = static_cast<double>(t_ns - before.t_ns) / static_cast<double>(gap);
  fix->t_ns = t_ns;
  fix->enu_m = (1.0 - w) * before.enu_m + w * after->enu_m;
  fix->accuracy_horizontal_m =
      (1.0 - w) * before.accuracy_horizontal_m + w * after->accuracy_horizontal_m;
  fix->accuracy_vertical_m =
      (1.0 - w) * before.accuracy_vertical_m + w * after->accuracy_vertical_m;
  return true;
}

// `excess_m` in units of `sigma_m`; infinite when a zero sigma rules out any.
double InSigmas(double excess_m, double sigma_m) {
  if (excess_m <= 0.0) return 0.0;
  return sigma_m > 0.0 ? excess_m / sigma_m : HUGE_VAL;
}

}  // namespace

TrackFit FitTrack(const Sim3d& enu_from_slam, const GnssEvidence& evidence,
                  const GnssPriorOptions& options) {
  const TimestampNs max_gap_ns = SecondsToNs(options.max_fix_gap_s);
  std::vector<Eigen::Vector3d> differences;
  double sigma_h = 0.0, sigma_v = 0.0;
  for (const StampedPoint& c : evidence.camera_world) {
    GnssFix fix;
    if (!FixAt(evidence.fixes, c.t_ns, max_gap_ns, &fix)) continue;
    differences.push_back(fix.enu_m - enu_from_slam * c.p);
    sigma_h += fix.accuracy_horizontal_m;
    sigma_v += fix.accuracy_vertical_m;
  }
  TrackFit fit;
  fit.used = static_cast<int>(differences.size());
  if (fit.used < options.min_fixes) return fit;
  for (const Eigen::Vector3d& d : differences) fit.offset_m += d;
  fit.offset_m /= fit.used;
  double sq = 0.0;
  for (const Eigen::Vector3d& d : differences) sq += (d - fit.offset_m).squaredNorm();
  fit.rms_m = std::sqrt(sq / fit.used);
  const double h = InSigmas(fit.offset_m.head<2>().norm() - options.max_lever_arm_m,
                            sigma_h / fit.used);
  const double v =
      InSigmas(std::abs(fit.offset_m.z()) - options.max_lever_arm_m, sigma_v / fit.used);
  fit.offset_sigmas = std::hypot(h, v);
  return fit;
}

std::string Disagreement(const TrackFit& fit, const GnssPriorOptions& options) {
  PTISIM_CHECK(fit.rms_m >= 0.0);
  char text[200];
  if (fit.rms_m > options.max_rms_m) {
    std::snprintf(text, sizeof(text),
                  "the track is %.2f m RMS from %d fixes (offset removed), over %.2f m",
                  fit.rms_m, fit.used, options.max_rms_m);
    return text;
  }
  if (fit.offset_sigmas > options.max_offset_sigmas) {
    std::snprintf(text, sizeof(text),
                  "the track is %.1f m off the fixes (%.1f sigma of their reported "
                  "accuracy, over %.1f)",
                  fit.offset_m.norm(), fit.offset_sigmas, options.max_offset_sigmas);
    return text;
  }
  return "";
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
  std::vector<TrackFit> fits;
  for (const ObjectHypothesis& h : hypotheses)
    fits.push_back(FitTrack(h.enu_from_slam, evidence, options));
  if (fits[0].rms_m < 0.0) {
    match->reason += "; GNSS cannot choose yet: " + std::to_string(fits[0].used) +
                     " camera positions with a fix, " +
                     std::to_string(options.min_fixes) + " needed";
    return false;
  }
  const auto by_rms = [](const TrackFit& a, const TrackFit& b) {
    return a.rms_m < b.rms_m;
  };
  const size_t best = std::min_element(fits.begin(), fits.end(), by_rms) - fits.begin();
  double runner_up = HUGE_VAL;
  for (size_t h = 0; h < fits.size(); ++h)
    if (h != best) runner_up = std::min(runner_up, fits[h].rms_m);
  char text[200];
  std::snprintf(
      text, sizeof(text),
      "GNSS: the track is %.2f m RMS from %d fixes (offset removed, %.1f m), the "
      "next hypothesis' %.2f m",
      fits[best].rms_m, fits[best].used, fits[best].offset_m.norm(), runner_up);
  const std::string disagreement = Disagreement(fits[best], options);
  if (!disagreement.empty() || runner_up - fits[best].rms_m < options.margin_m) {
    match->reason += std::string("; ") + text + ": GNSS cannot choose" +
                     (disagreement.empty() ? "" : " (" + disagreement + ")");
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
