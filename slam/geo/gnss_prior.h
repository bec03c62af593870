#pragma once
// A weak GNSS prior on the object association (our addition to Section 3.3).
// A layout the survey cannot tell apart from its own turned copy - a single
// T-type tower's three strings, symmetric under a half turn - fits two
// assignments equally well (MatchObjects reports them as `rivals`), and the
// two put the UAV on opposite sides of the tower, metres apart. A drone's
// civilian receiver is off by metres, but almost all of that is one slowly
// varying offset: the shape of the track it reports is good to decimetres.
// So the fixes only choose among the hypotheses the positions cannot decide
// even once every object is mapped (a symmetry of the survey); they never
// enter the transform.

#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slam/core/gnss.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"
#include "slam/geo/object_matching.h"

namespace ptisim::slam {

struct GnssPriorOptions {
  bool enabled = true;  // use the fixes when there are any
  // Fewest camera positions with a fix to decide on.
  int min_fixes = 10;
  // A camera position is compared with the fixes just before and after it
  // (interpolated) when they are at most this far apart, seconds.
  double max_fix_gap_s = 0.5;
  // The chosen hypothesis' track must agree with the fixes within this RMS
  // (offset removed), and every other one must disagree by at least
  // `margin_m` more. The civilian receiver's drift (sim/sensors/gnss.h: a
  // Gauss-Markov process of 0.25 / 0.25 / 0.30 m, 60 s, plus white noise)
  // leaves about 0.26 m over a one-minute flight and at most 0.48 m over any
  // length; a track further off than 0.6 m is a map too wrong to trust,
  // whichever hypothesis it fits (measured: docs/results.md, GNSS-aided
  // association).
  double max_rms_m = 0.6;
  double margin_m = 1.0;
  // The mean of the differences is the receiver's offset plus the antenna's
  // lever arm. Beyond `max_lever_arm_m` (horizontal and vertical), the offset
  // must stay within this many of the fixes' reported 1-sigma accuracies
  // (TrackFit::offset_sigmas). 4.0 is chi-square's 99.9 % point with 3
  // degrees of freedom (4.03): by the civilian receiver model's
  // offsets (3, 3 and 5 m per axis against 2.5 and 5 m reported), a right
  // track is ruled out about once in 270 flights (Monte Carlo, 200,000
  // draws). A track tens of metres from the fixes is a broken map.
  double max_offset_sigmas = 4.0;
  double max_lever_arm_m = 0.5;
  // min_fixes >= 3; positive gap, rms, margin, offset bound; lever arm >= 0
  bool Check() const;
};

// The fixes as they arrive, for another thread to read. Thread-safe.
class GnssLog {
 public:
  void Add(const GnssFix& fix);                        // times must increase strictly
  std::vector<GnssFix> Until(TimestampNs t_ns) const;  // those at or before t_ns
  bool empty() const;

 private:
  mutable std::mutex mutex_;
  std::vector<GnssFix> fixes_;  // by time
};

// A position with a time.
struct StampedPoint {
  TimestampNs t_ns = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// What the receiver said against where the SLAM had the camera.
struct GnssEvidence {
  std::vector<GnssFix> fixes;              // enu_m in the survey's ENU frame, by time
  std::vector<StampedPoint> camera_world;  // camera centres, SLAM world, by time
};

// How the camera track that a transform implies compares with the fixes,
// over the camera positions with a fix: fix - enu_from_slam * centre.
struct TrackFit {
  int used = 0;  // camera positions with a fix
  // RMS of the differences less their mean: the shape of the track against
  // the fixes'. -1 when fewer than `min_fixes` positions have a fix.
  double rms_m = -1.0;
  // Their mean: the receiver's offset plus the antenna's lever arm, one
  // constant, which tells no symmetric hypotheses apart but can rule out a
  // track metres beyond what the receiver reports.
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  // That offset beyond `max_lever_arm_m`, horizontal and vertical, in the
  // reported 1-sigma accuracies (mean over the fixes used), as one norm:
  // sqrt((h / sigma_h)^2 + (v / sigma_v)^2). Infinite for an offset a
  // receiver reporting zero accuracy cannot have.
  double offset_sigmas = 0.0;
};

// Fits `enu_from_slam`'s track to the evidence (see TrackFit).
TrackFit FitTrack(const Sim3d& enu_from_slam, const GnssEvidence& evidence,
                  const GnssPriorOptions& options);

// Why the fixes rule the track out, or "" when they could have come from it
// (within max_rms_m and max_offset_sigmas). Needs fit.rms_m >= 0.
std::string Disagreement(const TrackFit& fit, const GnssPriorOptions& options);

// Whether the motion between two hypotheses (second_enu_from_slam *
// first_enu_from_slam^-1, ENU to ENU) maps every surveyed object to within
// `tolerance_m` of another one, one to one: a symmetry of the whole survey,
// which no object mapped later can break.
bool IsSurveySymmetry(const Sim3d& first_enu_from_slam, const Sim3d& second_enu_from_slam,
                      const std::vector<Eigen::Vector3d>& survey_enu, double tolerance_m);

// Among an ambiguous match's best hypothesis and its rivals, chooses the one
// whose track agrees with the fixes (no Disagreement) when every other one's
// rms_m is margin_m more: it becomes the match (not ambiguous, no reason,
// `chosen_by` says how; the others stay as rivals). Only when every rival is
// a symmetry of the survey (`survey_enu`, within `tolerance_m`): an
// ambiguity that only comes from objects not mapped yet is left to the
// positions, which more objects will decide. Otherwise the match is left
// ambiguous and `reason` says why the fixes did not choose. Returns whether
// it chose. A match without rivals is left as it is.
bool ResolveWithGnss(ObjectMatch* match, const GnssEvidence& evidence,
                     const std::vector<Eigen::Vector3d>& survey_enu, double tolerance_m,
                     const GnssPriorOptions& options);

}  // namespace ptisim::slam
