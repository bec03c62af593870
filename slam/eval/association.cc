#include "slam/eval/association.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <numeric>

#include "slam/core/check.h"

namespace ptisim::slam {
namespace {

// Indices of `poses` in increasing time (stable for equal times).
std::vector<int> TimeOrder(const std::vector<StampedPose>& poses) {
  std::vector<int> order(poses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return poses[a].t_ns < poses[b].t_ns; });
  return order;
}

struct Candidate {
  TimestampNs abs_dt_ns;
  int est_rank;    // position in the estimate's time order
  int truth_rank;  // position in the truth's time order
};

// True when matching est_rank to truth_rank keeps the accepted matches
// (estimate rank -> truth rank) strictly increasing in both.
bool KeepsOrder(const std::map<int, int>& accepted, int est_rank, int truth_rank) {
  const auto next = accepted.upper_bound(est_rank);
  if (next != accepted.end() && next->second <= truth_rank) return false;
  if (next != accepted.begin() && std::prev(next)->second >= truth_rank) return false;
  return true;
}

std::vector<MatchedPose> AssociateNearest(const std::vector<StampedPose>& estimate,
                                          const std::vector<StampedPose>& truth,
                                          TimestampNs max_dt_ns) {
  const std::vector<int> est_order = TimeOrder(estimate);
  const std::vector<int> truth_order = TimeOrder(truth);
  // Every pair within max_dt, found with a window sliding over sorted truth.
  std::vector<Candidate> candidates;
  size_t lo = 0;
  for (size_t e = 0; e < est_order.size(); ++e) {
    const TimestampNs t = estimate[est_order[e]].t_ns;
    while (lo < truth_order.size() && truth[truth_order[lo]].t_ns < t - max_dt_ns) ++lo;
    for (size_t k = lo;
         k < truth_order.size() && truth[truth_order[k]].t_ns <= t + max_dt_ns; ++k) {
      candidates.push_back({std::llabs(truth[truth_order[k]].t_ns - t),
                            static_cast<int>(e), static_cast<int>(k)});
    }
  }
  // Greedy from the closest pair, as TUM's associate.py, plus the order
  // constraint so no two matches cross in time.
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.abs_dt_ns < b.abs_dt_ns; });
  std::map<int, int> accepted;  // estimate rank -> truth rank
  std::vector<bool> truth_used(truth.size(), false);
  for (const Candidate& c : candidates) {
    if (accepted.count(c.est_rank) || truth_used[c.truth_rank]) continue;
    if (!KeepsOrder(accepted, c.est_rank, c.truth_rank)) continue;
    accepted[c.est_rank] = c.truth_rank;
    truth_used[c.truth_rank] = true;
  }
  std::vector<MatchedPose> matches;
  matches.reserve(accepted.size());
  for (const auto& [est_rank, truth_rank] : accepted) {
    const StampedPose& e = estimate[est_order[est_rank]];
    const StampedPose& g = truth[truth_order[truth_rank]];
    matches.push_back({e.t_ns, g.t_ns - e.t_ns, est_order[est_rank],
                       truth_order[truth_rank], e.world_from_cam, g.world_from_cam});
  }
  return matches;
}

std::vector<MatchedPose> AssociateInterpolated(const std::vector<StampedPose>& estimate,
                                               const std::vector<StampedPose>& truth,
                                               TimestampNs max_gap_ns) {
  const std::vector<int> est_order = TimeOrder(estimate);
  const std::vector<int> truth_order = TimeOrder(truth);
  std::vector<MatchedPose> matches;
  size_t k = 0;  // truth rank of the last truth pose at or before t
  for (int e : est_order) {
    const TimestampNs t = estimate[e].t_ns;
    while (k + 1 < truth_order.size() && truth[truth_order[k + 1]].t_ns <= t) ++k;
    if (truth_order.empty() || truth[truth_order[k]].t_ns > t) continue;  // before truth
    const StampedPose& a = truth[truth_order[k]];
    if (a.t_ns == t) {
      matches.push_back(
          {t, 0, e, truth_order[k], estimate[e].world_from_cam, a.world_from_cam});
      continue;
    }
    if (k + 1 >= truth_order.size()) continue;  // after the truth ends
    const StampedPose& b = truth[truth_order[k + 1]];
    if (b.t_ns - a.t_ns > max_gap_ns) continue;
    const double alpha =
        static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    matches.push_back({t, 0, e, truth_order[k], estimate[e].world_from_cam,
                       Interpolate(a.world_from_cam, b.world_from_cam, alpha)});
  }
  return matches;
}

std::string Range(const std::vector<StampedPose>& poses) {
  if (poses.empty()) return "(no poses)";
  const auto [lo, hi] = std::minmax_element(
      poses.begin(), poses.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%.3f-%.3f s (%zu poses)", NsToSeconds(lo->t_ns),
                NsToSeconds(hi->t_ns), poses.size());
  return buf;
}

}  // namespace

bool AssociationOptions::Check() const {
  return max_dt_ns >= 0 && max_interpolation_gap_ns > 0;
}

std::vector<MatchedPose> AssociateByTime(const std::vector<StampedPose>& estimate,
                                         const std::vector<StampedPose>& truth,
                                         const AssociationOptions& options) {
  PTISIM_CHECK(options.Check());
  if (options.interpolate_truth) {
    return AssociateInterpolated(estimate, truth, options.max_interpolation_gap_ns);
  }
  return AssociateNearest(estimate, truth, options.max_dt_ns);
}

std::string DescribeTimeRanges(const std::vector<StampedPose>& estimate,
                               const std::vector<StampedPose>& truth,
                               TimestampNs max_dt_ns) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), ", max dt %.3g ms",
                static_cast<double>(max_dt_ns) * 1e-6);
  return "estimate " + Range(estimate) + ", truth " + Range(truth) + buf;
}

}  // namespace ptisim::slam
