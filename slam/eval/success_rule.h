#pragma once
// Whether a SLAM run counts as a success, by the rule of the PTI-SLAM
// paper's Section 4.6.1 (Table 7): a run fails when tracking is lost and
// relocalisation never recovers it, or when the ATE RMSE is too large
// (0.8 m there, for a flight about a miniature tower), scaled here to the
// size of the flown trajectory.

#include <optional>
#include <string>
#include <vector>

#include "slam/core/sequence.h"
#include "slam/core/time.h"
#include "slam/eval/paper_reference.h"
#include "slam/eval/trajectory_error.h"

namespace ptisim::slam {

// Tracking state of one frame after initialisation.
struct FrameTracking {
  TimestampNs t_ns = 0;  // frame time
  bool tracked = false;  // a pose was estimated (tracked or relocalised)
};

// The verdict on one run.
struct RunVerdict {
  bool success = false;          // neither failure case happened
  std::string reason;            // why it failed, or a one-line summary of the pass
  double ate_threshold_m = 0.0;  // RMSE limit applied, m
  double scene_scale_m = 0.0;    // scale of the true trajectory, m (0 if overridden)
  double lost_tail_s = 0.0;      // time from the last tracked frame to the last frame
  // When the run broke (failures only): the first frame of the lost tail; the
  // first frame after initialisation when nothing was tracked, the first
  // true pose when never initialised; or (Judge with the AteResult) the first
  // pose whose error exceeds the limit.
  std::optional<TimestampNs> failure_t_ns;
};

// Judges runs by Section 4.6.1.
class SuccessRule {
 public:
  struct Options {
    // The paper's limit: "RMSE ... more than 0.8 meters" is a failure.
    double paper_ate_threshold_m = paper::kFailureAteRmseM;
    // Our reading of the paper's scene scale, m: its circumvolant flight
    // about a miniature tower observed at 1-3.8 m, i.e. an orbit of radius
    // about 2 m, whose RMS distance from its centroid is about 2 m.
    double paper_scene_scale_m = 2.0;
    // When > 0, the RMSE limit in metres, replacing the scaled one.
    double ate_threshold_m = 0.0;
    // Lost and never recovered: the frames after the last tracked one span
    // more than this many seconds (a short lost tail at the very end is
    // tolerated: relocalisation had no time to act).
    double max_lost_tail_s = 1.0;
    // True when the paper values are > 0 and the others >= 0.
    bool Check() const;
  };

  explicit SuccessRule(const Options& options);

  // Scale of a trajectory: RMS distance of its positions from their
  // centroid, m (the radius for a circular orbit). 0 for no poses.
  static double SceneScaleM(const std::vector<StampedPose>& truth);
  // The RMSE limit for a flight along `truth`: the override when set, else
  // paper_ate_threshold_m * SceneScaleM(truth) / paper_scene_scale_m.
  double AteThresholdM(const std::vector<StampedPose>& truth) const;

  // The verdict for a run with per-frame tracking `frames` (after
  // initialisation, in frame order; empty means never initialised), its ATE
  // RMSE (nullopt when it could not be computed: also a failure) and the
  // true trajectory that sets the scale.
  RunVerdict Judge(const std::vector<FrameTracking>& frames,
                   std::optional<double> ate_rmse_m,
                   const std::vector<StampedPose>& truth) const;
  // The same from the ATE itself (no RMSE when !ate.ok()), which also dates
  // an ATE failure.
  RunVerdict Judge(const std::vector<FrameTracking>& frames, const AteResult& ate,
                   const std::vector<StampedPose>& truth) const;

 private:
  Options options_;
};

}  // namespace ptisim::slam
