#pragma once
// Automatic association of SLAM objects with surveyed objects. Section 3.3
// of the paper matched them by hand and names the automatic matching an open
// problem; here it is a hypothesise-and-verify search over Sim(3):
// triangles of SLAM objects against ordered triangles of surveyed objects,
// pruned by their side lengths up to scale, fitted by Umeyama, scored by the
// inliers they explain, refitted on all inliers.
//
// The answer can be geometrically ambiguous: a tower symmetric under a
// 180-degree turn about the vertical fits in two ways, and no choice from the
// positions alone is right. Such a layout is reported as `ambiguous`.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "slam/core/transform.h"

namespace ptisim::slam {

struct ObjectMatchingOptions {
  double inlier_m = 0.15;  // residual (ENU metres, after the fit) of an inlier pair
  int min_pairs = 3;       // fewest pairs of an answer (Umeyama needs 3)
  double ambiguity_margin =
      0.25;                     // a conflicting answer this close in score -> ambiguous
  double min_scale = 0.0;       // lower bound on ENU metres per SLAM unit (0 = none)
  double max_scale = 0.0;       // upper bound on ENU metres per SLAM unit (0 = none)
  int max_slam_triples = 1000;  // SLAM triangles tried; more than this: a seeded sample
  // Fewest pairs of an answer as a fraction of min(#SLAM, #surveyed): three
  // or four pairs always fit some wrong layout (even a mirror image), so an
  // answer that leaves most objects unexplained is refused.
  double min_inlier_fraction = 0.6;
  // Two SLAM objects nearer than this to each other (ENU metres, after the
  // fit) are copies of one object the object map has not merged yet: both
  // can lie within inlier_m of one surveyed object.
  double copy_m() const { return 2.0 * inlier_m; }
  bool Check()
      const;  // positive inlier_m, min_pairs >= 3, sane bounds, fraction in [0, 1]
};

// One assignment and the similarity it implies.
struct ObjectHypothesis {
  std::vector<std::pair<int, int>> pairs;  // (slam index, survey index), by slam index
  Sim3d enu_from_slam;                     // fitted on `pairs` (Umeyama)
  double rms_m = 0.0;                      // RMS residual of the pairs, ENU metres
  double score = 0.0;                      // inliers - rms_m / inlier_m
};

// The association: the best hypothesis, and what else fits about as well.
struct ObjectMatch : ObjectHypothesis {
  bool ambiguous = false;  // another assignment fits about as well
  std::string reason;      // why it failed or is ambiguous ("" when fine)
  // When ambiguous by a conflicting assignment: every conflicting one within
  // ambiguity_margin of the best that would pass as an answer itself, best
  // first. Something other than the positions may choose among them
  // (gnss_prior.h).
  std::vector<ObjectHypothesis> rivals;
  std::string chosen_by;  // what chose this one among rivals ("" for the positions)
  // At least 3 pairs, not ambiguous, no failure reason.
  bool ok() const;
};

// Associates `slam_world` (centroids in the SLAM world frame: unknown scale,
// rotation and translation; may include ghosts and miss surveyed objects)
// with `survey_enu` (ENU metres). Each answer's score is
//   inliers - rms_m / inlier_m,
// so an extra inlier outweighs any RMS. The best answer is returned; it is
// `ambiguous` when an answer with a conflicting assignment (a SLAM object
// paired with another surveyed one, or a surveyed object with another SLAM
// one more than copy_m() away: nearer ones are copies of one object)
// scores within `ambiguity_margin` of it, or when
// its inliers are nearly collinear; an ambiguous answer still carries the
// best pairs and transform, and the conflicting ones as `rivals`. An
// answer with too few pairs (min_pairs,
// min_inlier_fraction) fails with a reason but keeps its pairs for
// diagnosis. Only proper rotations are considered: a mirror
// image of the layout does not match. Cost: C(n,3) (capped) SLAM triangles
// times m(m-1)(m-2) surveyed ones, so keep the survey to the region in view
// (tens of objects). Deterministic.
ObjectMatch MatchObjects(const std::vector<Eigen::Vector3d>& slam_world,
                         const std::vector<Eigen::Vector3d>& survey_enu,
                         const ObjectMatchingOptions& options);

// Umeyama's least-squares similarity (IEEE TPAMI 13(4), 1991) mapping
// `from[i]` onto `to[i]`; proper rotation. Needs >= 3 pairs of equal count.
Sim3d FitSim3(const std::vector<Eigen::Vector3d>& from,
              const std::vector<Eigen::Vector3d>& to);

// RMS distance of the points from their centroid along the second principal
// axis, in their units: about 0 for collinear points (rotation about their
// line undetermined). Needs >= 1 point.
double SecondaryExtent(const std::vector<Eigen::Vector3d>& points);

}  // namespace ptisim::slam
