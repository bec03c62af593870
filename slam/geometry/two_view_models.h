#pragma once
// The two models of a two-view match set and what they imply about motion:
// homography H21 (x2 ~ H21 x1, planar scene or pure rotation) and fundamental
// matrix F21 (x2^T F21 x1 = 0, general scene). Estimation, ORB-SLAM-style
// scoring, and decomposition into motion hypotheses. Pixels are undistorted.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "slam/core/transform.h"

namespace ptisim::slam {

// Score of one model over all pairs (Mur-Artal et al., ORB-SLAM, T-RO 2015,
// sec. IV-A): each image in which a pair's chi-square is inside the gate adds
// (gate - chi2); `inlier` requires the gate in both images.
struct ModelScore {
  double score = 0.0;        // sum of (gate - chi2) over gated residuals
  int num_inliers = 0;       // pairs inside the gate in both images
  std::vector<bool> inlier;  // per pair
};

// Hartley normalisation of the pixels selected by `subset`: the returned T
// moves their centroid to 0 and scales their mean distance to sqrt(2).
Eigen::Matrix3d NormalizingTransform(const std::vector<Eigen::Vector2d>& pixels,
                                     const std::vector<int>& subset);

// H21 from >= 4 pairs by the normalised DLT; nullopt when the pairs do not
// fix it (three collinear points, repeated points) or it is singular.
std::optional<Eigen::Matrix3d> EstimateHomography(
    const std::vector<Eigen::Vector2d>& pixels1,
    const std::vector<Eigen::Vector2d>& pixels2, const std::vector<int>& subset);

// F21 from >= 8 pairs by the normalised 8-point algorithm with rank-2
// enforcement; nullopt when the pairs do not fix it. Unit Frobenius norm.
std::optional<Eigen::Matrix3d> EstimateFundamental(
    const std::vector<Eigen::Vector2d>& pixels1,
    const std::vector<Eigen::Vector2d>& pixels2, const std::vector<int>& subset);

// Symmetric transfer error of H21 in both images, gate kChi2TwoDof95 on
// |x - H x'|^2 / sigma^2.
ModelScore ScoreHomography(const Eigen::Matrix3d& h21,
                           const std::vector<Eigen::Vector2d>& pixels1,
                           const std::vector<Eigen::Vector2d>& pixels2, double sigma_px);

// Point-to-epipolar-line distance in both images, gate kChi2OneDof95 on
// d^2 / sigma^2, scored with kChi2TwoDof95 - d^2 / sigma^2 to compare with H.
ModelScore ScoreFundamental(const Eigen::Matrix3d& f21,
                            const std::vector<Eigen::Vector2d>& pixels1,
                            const std::vector<Eigen::Vector2d>& pixels2, double sigma_px);

// Sampson distance (px, signed) of a pair to the epipolar geometry F21: the
// first-order geometric error of x2^T F21 x1 = 0 (H&Z eq. 11.9).
double SampsonErrorPx(const Eigen::Matrix3d& f21, const Eigen::Vector2d& pixel1,
                      const Eigen::Vector2d& pixel2);

// Essential matrix [t]x R of a motion cam2_from_cam1.
Eigen::Matrix3d EssentialFromMotion(const Rigid3d& cam2_from_cam1);

// Fundamental matrix K^-T E K^-1 of a motion seen by one camera with K = k.
Eigen::Matrix3d FundamentalFromMotion(const Rigid3d& cam2_from_cam1,
                                      const Eigen::Matrix3d& k);

// Motion (|t| = 1) minimising the Huber-robust Sampson error of the `subset`
// pairs, by Levenberg-Marquardt over rotation and translation direction (5
// dof), from `cam2_from_cam1`. Unlike the 8-point F (7 dof) it enforces the
// essential-matrix constraints. Huber threshold sqrt(3.841) sigma_px.
Rigid3d RefineRelativePose(const Rigid3d& cam2_from_cam1, const Eigen::Matrix3d& k,
                           const std::vector<Eigen::Vector2d>& pixels1,
                           const std::vector<Eigen::Vector2d>& pixels2,
                           const std::vector<int>& subset, double sigma_px,
                           int max_iterations = 20);

// The 8 motion hypotheses cam2_from_cam1 (|t| = 1) of H21 by Faugeras &
// Lustman's decomposition; empty when K^-1 H K has a repeated singular value
// (pure rotation or a degenerate H), where the translation is undefined.
std::vector<Rigid3d> DecomposeHomography(const Eigen::Matrix3d& h21,
                                         const Eigen::Matrix3d& k);

// The 4 motion hypotheses cam2_from_cam1 (|t| = 1) of an essential matrix
// E21 = [t]x R: (R1, t), (R1, -t), (R2, t), (R2, -t).
std::vector<Rigid3d> DecomposeEssential(const Eigen::Matrix3d& e21);

}  // namespace ptisim::slam
