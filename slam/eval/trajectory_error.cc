#include "slam/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "slam/core/check.h"

namespace ptisim::slam {
namespace {

// Aligns the matched estimated positions to the truth; "" or why not.
std::string Align(const std::vector<MatchedPose>& matches, Alignment alignment,
                  Sim3d* truth_from_estimate) {
  if (matches.empty()) return "no matched poses";
  std::vector<Eigen::Vector3d> est, truth;
  est.reserve(matches.size());
  truth.reserve(matches.size());
  for (const MatchedPose& m : matches) {
    est.push_back(m.estimate.translation);
    truth.push_back(m.truth.translation);
  }
  const std::optional<Sim3d> t = AlignPositions(est, truth, alignment);
  if (!t) {
    return std::to_string(matches.size()) + " matched poses cannot fix a " +
           AlignmentName(alignment) +
           " alignment (need >= " + std::to_string(kMinAlignmentPoints) +
           " not on one line)";
  }
  *truth_from_estimate = *t;
  return "";
}

std::string NoMatchMessage(const std::vector<StampedPose>& estimate,
                           const std::vector<StampedPose>& truth, TimestampNs max_dt_ns) {
  return "no estimated pose has a truth pose within the time tolerance; do the "
         "timestamps overlap? " +
         DescribeTimeRanges(estimate, truth, max_dt_ns);
}

// Rotation angle of a unit quaternion, degrees in [0, 180].
double AngleDeg(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) * 180.0 / M_PI;
}

// Index j > i of the match whose time offset from match i is closest to
// delta_ns, or -1 when none is within 10 % of delta_ns.
int PartnerIndex(const std::vector<MatchedPose>& matches, size_t i,
                 TimestampNs delta_ns) {
  const TimestampNs target = matches[i].t_ns + delta_ns;
  const auto first = std::lower_bound(
      matches.begin() + static_cast<std::ptrdiff_t>(i) + 1, matches.end(), target,
      [](const MatchedPose& m, TimestampNs t) { return m.t_ns < t; });
  const TimestampNs tolerance_ns = delta_ns / 10;
  int best = -1;
  TimestampNs best_err = tolerance_ns + 1;
  for (auto it : {first, first - 1}) {
    if (it <= matches.begin() + static_cast<std::ptrdiff_t>(i) || it >= matches.end())
      continue;
    const TimestampNs err = std::llabs(it->t_ns - target);
    if (err < best_err) {
      best_err = err;
      best = static_cast<int>(it - matches.begin());
    }
  }
  return best;
}

}  // namespace

ErrorStats Summarize(std::vector<double> values) {
  ErrorStats s;
  if (values.empty()) return s;
  s.count = static_cast<int>(values.size());
  const double n = static_cast<double>(values.size());
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double var = 0.0;  // two-pass: no cancellation when the spread is small
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(var / n);
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  const size_t mid = values.size() / 2;
  s.median = values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
  return s;
}

AteResult ComputeAte(const std::vector<MatchedPose>& matches, Alignment alignment) {
  AteResult r;
  r.alignment = alignment;
  r.matched = static_cast<int>(matches.size());
  r.failure = Align(matches, alignment, &r.truth_from_estimate);
  if (!r.ok()) return r;
  // ATE as in Sturm et al. 2012 and the paper's Table 2: per pose, the
  // truth position minus the aligned estimated position, summarised per ENU
  // axis (absolute value) and as its Euclidean norm.
  std::vector<double> ex, ey, ez;
  for (const MatchedPose& m : matches) {
    const Eigen::Vector3d e =
        m.truth.translation - r.truth_from_estimate * m.estimate.translation;
    ex.push_back(std::abs(e.x()));
    ey.push_back(std::abs(e.y()));
    ez.push_back(std::abs(e.z()));
    r.per_pose_error_m.push_back(e.norm());
    r.t_ns.push_back(m.t_ns);
  }
  r.x = Summarize(std::move(ex));
  r.y = Summarize(std::move(ey));
  r.z = Summarize(std::move(ez));
  r.resultant = Summarize(r.per_pose_error_m);
  return r;
}

AteResult ComputeAte(const std::vector<StampedPose>& estimate,
                     const std::vector<StampedPose>& truth, Alignment alignment,
                     TimestampNs max_dt_ns) {
  AssociationOptions options;
  options.max_dt_ns = max_dt_ns;
  AteResult r = ComputeAte(AssociateByTime(estimate, truth, options), alignment);
  if (r.matched == 0) r.failure = NoMatchMessage(estimate, truth, max_dt_ns);
  return r;
}

RpeResult ComputeRpe(const std::vector<MatchedPose>& matches, TimestampNs delta_ns,
                     Alignment alignment) {
  PTISIM_CHECK(delta_ns > 0) << delta_ns;
  PTISIM_CHECK(std::is_sorted(
      matches.begin(), matches.end(),
      [](const MatchedPose& a, const MatchedPose& b) { return a.t_ns < b.t_ns; }));
  RpeResult r;
  r.alignment = alignment;
  r.delta_ns = delta_ns;
  // Only a Sim(3) alignment changes relative motion (by its scale), so
  // none and se3 need no alignment, and work for collinear paths too.
  if (matches.empty()) {
    r.failure = "no matched poses";
    return r;
  }
  if (alignment == Alignment::kSim3) {
    Sim3d truth_from_estimate;
    r.failure = Align(matches, alignment, &truth_from_estimate);
    if (!r.ok()) return r;
    r.scale = truth_from_estimate.scale;
  }
  // Sturm et al. 2012, eq. (1): E_i = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j). A global
  // rotation and translation cancel in P_i^-1 P_j.
  std::vector<double> trans_m, rot_deg;
  for (size_t i = 0; i < matches.size(); ++i) {
    const int j = PartnerIndex(matches, i, delta_ns);
    if (j < 0) continue;
    Rigid3d est_i_from_j = matches[i].estimate.Inverse() * matches[j].estimate;
    est_i_from_j.translation *= r.scale;
    const Rigid3d truth_i_from_j = matches[i].truth.Inverse() * matches[j].truth;
    const Rigid3d error = truth_i_from_j.Inverse() * est_i_from_j;
    trans_m.push_back(error.translation.norm());
    rot_deg.push_back(AngleDeg(error.rotation));
  }
  r.pairs = static_cast<int>(trans_m.size());
  if (r.pairs == 0) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "no pose pairs %.3f s (+-10 %%) apart among %zu matched poses",
                  NsToSeconds(delta_ns), matches.size());
    r.failure = buf;
    return r;
  }
  r.translation_m = Summarize(std::move(trans_m));
  r.rotation_deg = Summarize(std::move(rot_deg));
  return r;
}

RpeResult ComputeRpe(const std::vector<StampedPose>& estimate,
                     const std::vector<StampedPose>& truth, TimestampNs delta_ns,
                     Alignment alignment, TimestampNs max_dt_ns) {
  AssociationOptions options;
  options.max_dt_ns = max_dt_ns;
  const std::vector<MatchedPose> matches = AssociateByTime(estimate, truth, options);
  RpeResult r = ComputeRpe(matches, delta_ns, alignment);
  if (matches.empty()) r.failure = NoMatchMessage(estimate, truth, max_dt_ns);
  return r;
}

}  // namespace ptisim::slam
