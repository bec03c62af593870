#pragma once
// Monocular two-view initialisation: from matched undistorted pixels of two
// frames, the relative motion (translation up to scale) and the triangulated
// points. ORB-SLAM's initialiser (Mur-Artal et al., T-RO 2015, sec. IV):
// homography and fundamental matrix by RANSAC side by side, the model chosen
// by their score ratio, then the motion hypothesis that clearly wins the
// cheirality and reprojection tests. On the F path the essential matrix is
// refined (robust Sampson error) before its decomposition.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

struct TwoViewOptions {
  int ransac_iterations = 200;     // minimal-set draws shared by H and F
  double sigma_px = 1.0;           // keypoint noise standard deviation, pixels
  double min_parallax_deg = 1.0;   // parallax of the 50th-largest good point, degrees
  int min_triangulated = 50;       // good points the winning hypothesis needs
  double homography_ratio = 0.40;  // choose H when S_H / (S_H + S_F) > this
  // The winner also needs this fraction of the chosen model's inliers good.
  double min_good_fraction = 0.9;
  // H: second-best distinct hypothesis must have < this x the best's good points.
  double homography_ambiguity_ratio = 0.75;
  // F: same for the four essential-matrix hypotheses.
  double fundamental_ambiguity_ratio = 0.7;
  // Points with less parallax count as good but are not returned (their depth
  // is noise), degrees.
  double min_point_parallax_deg = 0.36;
  // F path: refine the motion of E = K^T F K by robust Sampson-error
  // Levenberg-Marquardt on the inliers (5 dof) before decomposing it.
  bool refine_essential = true;
  uint64_t seed = 0;  // RANSAC sampling seed

  // True when every field is in range.
  bool Check() const;
};

// Why InitializeTwoView refused.
enum class TwoViewStatus {
  kSuccess,             // a result was returned
  kTooFewMatches,       // fewer pairs than max(8, min_triangulated)
  kNoModel,             // neither H nor F could be estimated
  kDegenerateMotion,    // the chosen model yields no motion (pure rotation)
  kTooFewTriangulated,  // best hypothesis has too few good points
  kLowParallax,         // 50th-largest parallax below min_parallax_deg
  kNoClearWinner,       // a distinct hypothesis explains almost as many points
};

// Short English name of a status, for logs.
const char* TwoViewStatusName(TwoViewStatus status);

struct TwoViewResult {
  enum Model { kHomography, kFundamental };

  Rigid3d cam2_from_cam1;  // relative motion, |translation| = 1
  // Per input pair: the point in camera-1 coordinates (at the |t| = 1 scale),
  // nullopt when not triangulated or rejected.
  std::vector<std::optional<Eigen::Vector3d>> points_cam1;
  std::vector<bool> inlier;    // per input pair: inlier of the chosen model
  Model model = kFundamental;  // which model the motion came from
  double score_ratio = 0.0;    // S_H / (S_H + S_F)
  double parallax_deg = 0.0;   // 50th-largest parallax of the good points, degrees
  int num_triangulated = 0;    // number of set entries in points_cam1
};

// Two-view initialisation from matched pairs (index i in both vectors are one
// match, undistorted pixels of `camera`, only K is used). Returns nullopt on
// refusal and, when `status` is given, stores why there. Deterministic for a
// given options.seed.
std::optional<TwoViewResult> InitializeTwoView(
    const TwoViewOptions& options, const Camera& camera,
    const std::vector<Eigen::Vector2d>& pixels1,
    const std::vector<Eigen::Vector2d>& pixels2, TwoViewStatus* status = nullptr);

}  // namespace ptisim::slam
