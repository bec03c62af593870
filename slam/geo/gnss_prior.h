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
  bool Check() const;  // min_fixes >= 3, positive gap, rms and margin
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

// How far the camera track that `enu_from_slam` implies is from the fixes:
// the RMS, over the camera positions with a fix, of (fix - enu_from_slam *
// centre) less its mean. The mean is the receiver's offset plus the
// antenna's lever arm: one constant, which tells no hypotheses apart. -1
// when fewer than `min_fixes` positions have a fix. `used` (if non-null)
// gets their number.
double TrackDisagreement(const Sim3d& enu_from_slam, const GnssEvidence& evidence,
                         const GnssPriorOptions& options, int* used = nullptr);

// Whether the motion between two hypotheses (second_enu_from_slam *
// first_enu_from_slam^-1, ENU to ENU) maps every surveyed object to within
// `tolerance_m` of another one, one to one: a symmetry of the whole survey,
// which no object mapped later can break.
bool IsSurveySymmetry(const Sim3d& first_enu_from_slam, const Sim3d& second_enu_from_slam,
                      const std::vector<Eigen::Vector3d>& survey_enu, double tolerance_m);

// Among an ambiguous match's best hypothesis and its rivals, chooses the one
// whose track agrees with the fixes within max_rms_m when every other one
// disagrees by margin_m more: it becomes the match (not ambiguous, no reason,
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
