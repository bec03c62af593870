#pragma once
// Pairing estimated poses with ground-truth poses by timestamp, the first
// step of every trajectory metric.

#include <string>
#include <vector>

#include "slam/core/sequence.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// Default largest |t_estimate - t_truth| for a match: 10 ms (TUM's
// associate.py uses 20 ms; PTI-Sim truth shares the frame clock).
constexpr TimestampNs kDefaultMaxDtNs = 10'000'000;

// One estimated pose and the truth at (about) the same time.
struct MatchedPose {
  TimestampNs t_ns = 0;     // the estimate's timestamp
  TimestampNs dt_ns = 0;    // t_truth - t_estimate (0 when interpolated)
  int estimate_index = -1;  // index into the estimate vector
  int truth_index = -1;     // index into truth; the earlier one when interpolated
  Rigid3d estimate;         // world_from_cam, estimate's world
  Rigid3d truth;            // world_from_cam, truth's world
};

// How estimates find their truth.
struct AssociationOptions {
  // Largest |t_truth - t_estimate| for a nearest-neighbour match.
  TimestampNs max_dt_ns = kDefaultMaxDtNs;
  // Interpolate the truth at the estimate's time (slerp and linear) between
  // the two truth poses around it, instead of taking the nearest one.
  bool interpolate_truth = false;
  // With interpolate_truth: largest gap between the two truth poses, ns
  // (default 0.1 s); estimates in a longer gap or outside the truth's time
  // range stay unmatched.
  TimestampNs max_interpolation_gap_ns = 100'000'000;
  // True when max_dt_ns >= 0 and max_interpolation_gap_ns > 0.
  bool Check() const;
};

// Matches in increasing time. Nearest-neighbour mode: candidate pairs with
// |dt| <= max_dt_ns are accepted from the smallest |dt| up, each estimate
// and each truth used at most once, and only if the matched truth times
// keep the order of the estimate times (monotone). Inputs need not be
// sorted; equal timestamps are matched at most once each.
std::vector<MatchedPose> AssociateByTime(const std::vector<StampedPose>& estimate,
                                         const std::vector<StampedPose>& truth,
                                         const AssociationOptions& options = {});

// Why nothing matched, for a message: both time ranges (seconds) and sizes,
// e.g. "estimate 0.000-4.950 s (100 poses), truth 100.000-104.950 s (100
// poses), max dt 10 ms".
std::string DescribeTimeRanges(const std::vector<StampedPose>& estimate,
                               const std::vector<StampedPose>& truth,
                               TimestampNs max_dt_ns);

}  // namespace ptisim::slam
