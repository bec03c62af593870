#include "slam/geometry/two_view_geometry.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <utility>

#include "slam/core/angles.h"
#include "slam/core/check.h"
#include "slam/core/indices.h"
#include "slam/core/random.h"
#include "slam/geometry/triangulation.h"
#include "slam/geometry/two_view_models.h"

namespace ptisim::slam {
namespace {

constexpr int kTwoViewSampleSize = 8;  // F needs 8 pairs; H uses the first 4 of them
// ORB-SLAM's reprojection gate for initial points: 4 sigma^2 (2 sigma radius).
constexpr double kInitChi2 = 4.0;

// Best H and F over the RANSAC draws, with their scores.
struct RansacModels {
  std::optional<Eigen::Matrix3d> h21;
  ModelScore h_score;
  std::optional<Eigen::Matrix3d> f21;
  ModelScore f_score;
};

// Least-squares re-estimate on the current inliers, kept while the score
// grows (a few rounds): the minimal-set model carries the noise of 4 or 8
// pairs, the refit that of all inliers.
template <typename Estimate, typename Score>
void RefitOnInliers(const Estimate& estimate, const Score& score, size_t min_pairs,
                    std::optional<Eigen::Matrix3d>* model, ModelScore* best) {
  if (!*model) return;
  for (int round = 0; round < 3; ++round) {
    const std::vector<int> indices = TrueIndices(best->inlier);
    if (indices.size() < min_pairs) return;
    const std::optional<Eigen::Matrix3d> refit = estimate(indices);
    if (!refit) return;
    ModelScore refit_score = score(*refit);
    if (!(refit_score.score > best->score)) return;
    *model = refit;
    *best = std::move(refit_score);
  }
}

// ORB-SLAM's parallel RANSAC: every iteration draws one 8-pair set, fits H on
// its first 4 pairs and F on all 8, and scores both over all pairs.
RansacModels RunRansac(const TwoViewOptions& options,
                       const std::vector<Eigen::Vector2d>& pixels1,
                       const std::vector<Eigen::Vector2d>& pixels2) {
  const int n = static_cast<int>(pixels1.size());
  Rng rng(options.seed);
  std::vector<int> permutation(n);
  std::iota(permutation.begin(), permutation.end(), 0);
  std::vector<int> sample(kTwoViewSampleSize), sample_h(4);
  RansacModels best;
  for (int iteration = 0; iteration < options.ransac_iterations; ++iteration) {
    // Partial Fisher-Yates: the first 8 entries become a uniform 8-subset.
    for (int j = 0; j < kTwoViewSampleSize; ++j) {
      std::swap(permutation[j], permutation[rng.UniformInt(j, n - 1)]);
      sample[j] = permutation[j];
    }
    std::copy(sample.begin(), sample.begin() + 4, sample_h.begin());
    if (const auto h21 = EstimateHomography(pixels1, pixels2, sample_h)) {
      ModelScore score = ScoreHomography(*h21, pixels1, pixels2, options.sigma_px);
      if (!best.h21 || score.score > best.h_score.score) {
        best.h21 = h21;
        best.h_score = std::move(score);
      }
    }
    if (const auto f21 = EstimateFundamental(pixels1, pixels2, sample)) {
      ModelScore score = ScoreFundamental(*f21, pixels1, pixels2, options.sigma_px);
      if (!best.f21 || score.score > best.f_score.score) {
        best.f21 = f21;
        best.f_score = std::move(score);
      }
    }
  }
  RefitOnInliers(
      [&](const std::vector<int>& s) { return EstimateHomography(pixels1, pixels2, s); },
      [&](const Eigen::Matrix3d& h) {
        return ScoreHomography(h, pixels1, pixels2, options.sigma_px);
      },
      4, &best.h21, &best.h_score);
  RefitOnInliers(
      [&](const std::vector<int>& s) { return EstimateFundamental(pixels1, pixels2, s); },
      [&](const Eigen::Matrix3d& f) {
        return ScoreFundamental(f, pixels1, pixels2, options.sigma_px);
      },
      kTwoViewSampleSize, &best.f21, &best.f_score);
  return best;
}

// Outcome of triangulating the model inliers under one motion hypothesis.
struct HypothesisCheck {
  int num_good = 0;           // points passing cheirality and reprojection
  double parallax_deg = 0.0;  // parallax of the 50th most-parallax good point
  std::vector<std::optional<Eigen::Vector3d>> points_cam1;
};

// ORB-SLAM's CheckRT: triangulate each inlier with camera 1 at the origin;
// a point is good when it reprojects within 2 sigma in both images and,
// if it has measurable parallax, lies in front of both cameras. Points
// without parallax (at infinity) have no reliable depth sign: they count as
// good when their rays reproject, but are not returned.
HypothesisCheck CheckMotion(const TwoViewOptions& options, const Camera& camera,
                            const Rigid3d& cam2_from_cam1,
                            const std::vector<Eigen::Vector2d>& pixels1,
                            const std::vector<Eigen::Vector2d>& pixels2,
                            const std::vector<bool>& inlier) {
  const Rigid3d identity;
  const Eigen::Vector3d center2_cam1 = cam2_from_cam1.Inverse().translation;
  const double sigma2 = options.sigma_px * options.sigma_px;
  const double max_chi2_px2 = kInitChi2 * sigma2;
  const double cos_point_parallax = std::cos(options.min_point_parallax_deg / kRadToDeg);
  HypothesisCheck check;
  check.points_cam1.assign(pixels1.size(), std::nullopt);
  std::vector<double> parallaxes_deg;
  for (size_t i = 0; i < pixels1.size(); ++i) {
    if (!inlier[i]) continue;
    const std::optional<Eigen::Vector3d> point =
        TriangulatePoint(identity, cam2_from_cam1, UnprojectPinhole(camera, pixels1[i]),
                         UnprojectPinhole(camera, pixels2[i]));
    if (!point) continue;
    const double cos_parallax =
        ParallaxCosine(*point, Eigen::Vector3d::Zero(), center2_cam1);
    const bool measurable = cos_parallax < cos_point_parallax;
    bool good = false;
    if (measurable) {
      good = CheckTwoViewPoint(camera, identity, cam2_from_cam1, *point, pixels1[i],
                               pixels2[i], sigma2, sigma2, kInitChi2);
    } else {
      const Eigen::Vector3d point_cam2 = cam2_from_cam1 * *point;
      good =
          point->z() != 0.0 && point_cam2.z() != 0.0 &&
          (ProjectPinhole(camera, *point) - pixels1[i]).squaredNorm() <= max_chi2_px2 &&
          (ProjectPinhole(camera, point_cam2) - pixels2[i]).squaredNorm() <= max_chi2_px2;
    }
    if (!good) continue;
    ++check.num_good;
    parallaxes_deg.push_back(std::acos(std::clamp(cos_parallax, -1.0, 1.0)) * kRadToDeg);
    if (measurable) check.points_cam1[i] = *point;
  }
  // ORB-SLAM's CheckRT takes the parallax of the 50th point in decreasing
  // order, not the median: near points carry the baseline, far background
  // points (most of an outdoor image) would hide it.
  if (!parallaxes_deg.empty()) {
    const size_t rank = std::min<size_t>(50, parallaxes_deg.size() - 1);
    const auto nth = parallaxes_deg.begin() + static_cast<std::ptrdiff_t>(rank);
    std::nth_element(parallaxes_deg.begin(), nth, parallaxes_deg.end(),
                     std::greater<double>());
    check.parallax_deg = *nth;
  }
  return check;
}

// Two hypotheses that differ by less than this are one answer (near-repeated
// singular values of H give such pairs); only a distinct runner-up makes the
// winner ambiguous.
bool DistinctMotions(const Rigid3d& a, const Rigid3d& b) {
  constexpr double kSameRotationDeg = 1.0;
  constexpr double kSameDirectionDeg = 5.0;
  const double rotation_deg = a.rotation.angularDistance(b.rotation) * kRadToDeg;
  const double cos_direction =
      std::clamp(a.translation.normalized().dot(b.translation.normalized()), -1.0, 1.0);
  return rotation_deg > kSameRotationDeg ||
         std::acos(cos_direction) * kRadToDeg > kSameDirectionDeg;
}

// Index of the accepted hypothesis, or the reason for refusing all of them.
std::pair<int, TwoViewStatus> SelectHypothesis(const TwoViewOptions& options,
                                               const std::vector<Rigid3d>& hypotheses,
                                               const std::vector<HypothesisCheck>& checks,
                                               int num_model_inliers,
                                               double ambiguity_ratio) {
  int best = 0;
  for (size_t j = 1; j < checks.size(); ++j) {
    if (checks[j].num_good > checks[best].num_good) best = static_cast<int>(j);
  }
  int second_good = 0;
  for (size_t j = 0; j < checks.size(); ++j) {
    if (static_cast<int>(j) == best ||
        !DistinctMotions(hypotheses[j], hypotheses[best])) {
      continue;
    }
    second_good = std::max(second_good, checks[j].num_good);
  }
  const HypothesisCheck& winner = checks[best];
  const double min_good = std::max<double>(options.min_triangulated,
                                           options.min_good_fraction * num_model_inliers);
  if (winner.num_good < min_good) return {-1, TwoViewStatus::kTooFewTriangulated};
  if (winner.parallax_deg < options.min_parallax_deg)
    return {-1, TwoViewStatus::kLowParallax};
  if (second_good >= ambiguity_ratio * winner.num_good) {
    return {-1, TwoViewStatus::kNoClearWinner};
  }
  return {best, TwoViewStatus::kSuccess};
}

}  // namespace

bool TwoViewOptions::Check() const {
  return ransac_iterations > 0 && std::isfinite(sigma_px) && sigma_px > 0.0 &&
         std::isfinite(min_parallax_deg) && min_parallax_deg >= 0.0 &&
         min_triangulated >= 0 && homography_ratio >= 0.0 && homography_ratio <= 1.0 &&
         min_good_fraction >= 0.0 && min_good_fraction <= 1.0 &&
         homography_ambiguity_ratio > 0.0 && homography_ambiguity_ratio <= 1.0 &&
         fundamental_ambiguity_ratio > 0.0 && fundamental_ambiguity_ratio <= 1.0 &&
         min_point_parallax_deg >= 0.0 && min_point_parallax_deg < 90.0;
}

const char* TwoViewStatusName(TwoViewStatus status) {
  switch (status) {
    case TwoViewStatus::kSuccess:
      return "success";
    case TwoViewStatus::kTooFewMatches:
      return "too few matches";
    case TwoViewStatus::kNoModel:
      return "no homography or fundamental matrix";
    case TwoViewStatus::kDegenerateMotion:
      return "degenerate motion (pure rotation)";
    case TwoViewStatus::kTooFewTriangulated:
      return "too few triangulated points";
    case TwoViewStatus::kLowParallax:
      return "low parallax";
    case TwoViewStatus::kNoClearWinner:
      return "no clear winning motion hypothesis";
  }
  return "unknown";
}

std::optional<TwoViewResult> InitializeTwoView(
    const TwoViewOptions& options, const Camera& camera,
    const std::vector<Eigen::Vector2d>& pixels1,
    const std::vector<Eigen::Vector2d>& pixels2, TwoViewStatus* status) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(camera.Check());
  PTISIM_CHECK(pixels1.size() == pixels2.size());
  TwoViewStatus ignored_status;
  TwoViewStatus* out = status != nullptr ? status : &ignored_status;
  const auto refuse = [out](TwoViewStatus why) -> std::optional<TwoViewResult> {
    *out = why;
    return std::nullopt;
  };
  const int n = static_cast<int>(pixels1.size());
  if (n < std::max(kTwoViewSampleSize, options.min_triangulated)) {
    return refuse(TwoViewStatus::kTooFewMatches);
  }

  const RansacModels models = RunRansac(options, pixels1, pixels2);
  const double score_h = models.h21 ? models.h_score.score : 0.0;
  const double score_f = models.f21 ? models.f_score.score : 0.0;
  if (!(score_h + score_f > 0.0)) return refuse(TwoViewStatus::kNoModel);
  // Mur-Artal et al. 2015, eq. (4): R_H = S_H / (S_H + S_F).
  const double score_ratio = score_h / (score_h + score_f);
  const bool use_h =
      models.h21 && (!models.f21 || score_ratio > options.homography_ratio);
  const Eigen::Matrix3d k = camera.K();
  ModelScore chosen = use_h ? models.h_score : models.f_score;
  std::vector<Rigid3d> hypotheses;
  if (use_h) {
    hypotheses = DecomposeHomography(*models.h21, k);
  } else {
    hypotheses = DecomposeEssential(k.transpose() * *models.f21 * k);
    if (options.refine_essential) {
      // The four hypotheses share one E (and one Sampson error): refine any.
      const Rigid3d refined =
          RefineRelativePose(hypotheses[0], k, pixels1, pixels2,
                             TrueIndices(chosen.inlier), options.sigma_px);
      // Inliers of the refined epipolar geometry: the 7-dof F may fit the
      // noise better, but the 5-dof motion is the better estimate.
      chosen = ScoreFundamental(FundamentalFromMotion(refined, k), pixels1, pixels2,
                                options.sigma_px);
      hypotheses = DecomposeEssential(EssentialFromMotion(refined));
    }
  }
  if (hypotheses.empty()) return refuse(TwoViewStatus::kDegenerateMotion);
  std::vector<HypothesisCheck> checks;
  checks.reserve(hypotheses.size());
  for (const Rigid3d& cam2_from_cam1 : hypotheses) {
    checks.push_back(
        CheckMotion(options, camera, cam2_from_cam1, pixels1, pixels2, chosen.inlier));
  }
  const auto [best, why] = SelectHypothesis(
      options, hypotheses, checks, chosen.num_inliers,
      use_h ? options.homography_ambiguity_ratio : options.fundamental_ambiguity_ratio);
  if (best < 0) return refuse(why);

  TwoViewResult result;
  result.cam2_from_cam1 = hypotheses[best];
  result.points_cam1 = std::move(checks[best].points_cam1);
  result.inlier = chosen.inlier;
  result.model = use_h ? TwoViewResult::kHomography : TwoViewResult::kFundamental;
  result.score_ratio = score_ratio;
  result.parallax_deg = checks[best].parallax_deg;
  result.num_triangulated = static_cast<int>(std::count_if(
      result.points_cam1.begin(), result.points_cam1.end(),
      [](const std::optional<Eigen::Vector3d>& p) { return p.has_value(); }));
  *out = TwoViewStatus::kSuccess;
  return result;
}

}  // namespace ptisim::slam
