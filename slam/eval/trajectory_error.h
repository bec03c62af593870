#pragma once
// Trajectory accuracy as the PTI-SLAM paper reports it: absolute trajectory
// error (ATE) after alignment with per-axis and resultant statistics in the
// layout of Table 2, and relative pose error (RPE) over a fixed time step.

#include <cstdint>
#include <string>
#include <vector>

#include "slam/core/sequence.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"
#include "slam/eval/association.h"
#include "slam/eval/trajectory_alignment.h"

namespace ptisim::slam {

// Summary statistics of a set of non-negative errors (Table 2's columns).
// Units are the caller's: metres for positions, degrees, milliseconds.
struct ErrorStats {
  int count = 0;        // number of values
  double rmse = 0.0;    // sqrt(mean of squares)
  double mean = 0.0;    // arithmetic mean
  double median = 0.0;  // middle value; mean of the two middle ones for even count
  double max = 0.0;     // largest value
  double min = 0.0;     // smallest value
  double sd = 0.0;      // population standard deviation (rmse^2 = mean^2 + sd^2)
};

// Statistics of `values`; all zero (count 0) when empty. One function for
// every metric: errors in metres, degrees, timings in ms.
ErrorStats Summarize(std::vector<double> values);

// Absolute trajectory error after aligning the estimate to the truth.
struct AteResult {
  Alignment alignment = Alignment::kSim3;  // how the estimate was aligned
  Sim3d truth_from_estimate;               // the alignment found (identity for kNone)
  int matched = 0;                         // poses associated with the truth
  ErrorStats x, y, z;    // |component| of the position error, m (ENU axes)
  ErrorStats resultant;  // Euclidean position error, m
  std::vector<double> per_pose_error_m;  // Euclidean error of each matched pose
  std::vector<int64_t> t_ns;             // timestamp of each matched pose
  std::string failure;                   // why there is no result; "" on success
  // True when the statistics are meaningful.
  bool ok() const { return failure.empty(); }
};

// ATE of already associated poses: align positions (Umeyama), then the
// error of each aligned estimated position against the truth.
AteResult ComputeAte(const std::vector<MatchedPose>& matches, Alignment alignment);
// ATE with nearest-timestamp association within `max_dt_ns`.
AteResult ComputeAte(const std::vector<StampedPose>& estimate,
                     const std::vector<StampedPose>& truth, Alignment alignment,
                     TimestampNs max_dt_ns = kDefaultMaxDtNs);

// Relative pose error over pose pairs about `delta_ns` apart.
struct RpeResult {
  Alignment alignment = Alignment::kSim3;  // only its scale matters for RPE
  double scale = 1.0;                      // estimate scaled by this (sim3), else 1
  TimestampNs delta_ns = 0;                // requested time step
  int pairs = 0;                           // pose pairs evaluated
  ErrorStats translation_m;                // |translation of the relative error|, m
  ErrorStats rotation_deg;                 // angle of the relative error, degrees
  std::string failure;                     // why there is no result; "" on success
  // True when the statistics are meaningful.
  bool ok() const { return failure.empty(); }
};

// RPE (Sturm et al. 2012) of associated poses, in increasing time (as
// AssociateByTime returns them; checked): for each matched pose i, the
// matched pose j whose t_j - t_i is closest to delta_ns, accepted when
// within 10 % of delta_ns; error E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) with Q the
// truth and P the estimate (translations scaled by the Sim(3) scale for
// kSim3; a rigid alignment does not change relative motion).
RpeResult ComputeRpe(const std::vector<MatchedPose>& matches, TimestampNs delta_ns,
                     Alignment alignment);
// RPE with nearest-timestamp association within `max_dt_ns`.
RpeResult ComputeRpe(const std::vector<StampedPose>& estimate,
                     const std::vector<StampedPose>& truth, TimestampNs delta_ns,
                     Alignment alignment, TimestampNs max_dt_ns = kDefaultMaxDtNs);

}  // namespace ptisim::slam
