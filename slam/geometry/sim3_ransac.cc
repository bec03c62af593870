#include "slam/geometry/sim3_ransac.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "slam/core/check.h"
#include "slam/core/indices.h"
#include "slam/core/random.h"
#include "slam/geometry/triangulation.h"

namespace ptisim::slam {
namespace {

constexpr int kSim3SampleSize = 3;

// S12 mapping the selected point2_cam2 onto point1_cam1 in the least-squares
// sense (Umeyama, "Least-squares estimation of transformation parameters
// between two point patterns", PAMI 1991, with scale); nullopt when the fit
// is not a proper similarity (degenerate points, NaN).
std::optional<Sim3d> FitSim3(const std::vector<Sim3Match>& matches,
                             const std::vector<int>& subset) {
  Eigen::Matrix3Xd src(3, subset.size()), dst(3, subset.size());
  for (size_t k = 0; k < subset.size(); ++k) {
    src.col(k) = matches[subset[k]].point2_cam2;
    dst.col(k) = matches[subset[k]].point1_cam1;
  }
  const Eigen::Matrix4d transform = Eigen::umeyama(src, dst, true);
  if (!transform.allFinite()) return std::nullopt;
  const Eigen::Matrix3d scaled_rotation = transform.topLeftCorner<3, 3>();
  const double det = scaled_rotation.determinant();
  if (!(det > 0.0)) return std::nullopt;
  const double scale = std::cbrt(det);
  const Eigen::Matrix3d rotation = scaled_rotation / scale;
  return Sim3d(scale, Eigen::Quaterniond(rotation), transform.topRightCorner<3, 1>());
}

// Three points that span a plane; a collinear set leaves the rotation about
// their line free.
bool SpansPlane(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  constexpr double kMinSine = 1e-4;
  return ab.cross(ac).norm() > kMinSine * ab.norm() * ac.norm();
}

// Marks matches that reproject within the gate in both images; returns the count.
int ScoreSim3(const Sim3RansacOptions& options, const Camera& camera, const Sim3d& s12,
              const std::vector<Sim3Match>& matches, std::vector<bool>* inlier) {
  const Sim3d s21 = s12.Inverse();
  int count = 0;
  inlier->assign(matches.size(), false);
  for (size_t i = 0; i < matches.size(); ++i) {
    const Sim3Match& m = matches[i];
    const double e1 = SquaredReprojectionErrorPx2(camera, s12 * m.point2_cam2, m.pixel1);
    if (!(e1 <= options.chi2_threshold * m.sigma2_1_px2)) continue;
    const double e2 = SquaredReprojectionErrorPx2(camera, s21 * m.point1_cam1, m.pixel2);
    if (!(e2 <= options.chi2_threshold * m.sigma2_2_px2)) continue;
    (*inlier)[i] = true;
    ++count;
  }
  return count;
}

// Draws needed so that one all-inlier 3-set is drawn with `probability`
// when a fraction `inlier_ratio` of matches are inliers (Fischler & Bolles).
int RequiredIterations(double inlier_ratio, double probability, int max_iterations) {
  const double all_inlier = std::pow(inlier_ratio, kSim3SampleSize);
  if (all_inlier >= 1.0 - 1e-12) return 1;
  if (!(all_inlier > 0.0)) return max_iterations;
  const double needed =
      std::ceil(std::log(1.0 - probability) / std::log(1.0 - all_inlier));
  return static_cast<int>(std::clamp(needed, 1.0, static_cast<double>(max_iterations)));
}

}  // namespace

bool Sim3RansacOptions::Check() const {
  return max_iterations > 0 && min_inliers >= kSim3SampleSize && probability > 0.0 &&
         probability < 1.0 && std::isfinite(chi2_threshold) && chi2_threshold > 0.0;
}

std::optional<Sim3Result> EstimateSim3Ransac(const Sim3RansacOptions& options,
                                             const Camera& camera,
                                             const std::vector<Sim3Match>& matches) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(camera.Check());
  const int n = static_cast<int>(matches.size());
  if (n < options.min_inliers) return std::nullopt;

  Rng rng(options.seed);
  std::vector<int> permutation(n);
  std::iota(permutation.begin(), permutation.end(), 0);
  std::vector<int> sample(kSim3SampleSize);
  std::optional<Sim3d> best;
  std::vector<bool> best_inlier, inlier;
  int best_count = 0;
  int required = options.max_iterations;
  for (int iteration = 0; iteration < required; ++iteration) {
    // Partial Fisher-Yates: the first 3 entries become a uniform 3-subset.
    for (int j = 0; j < kSim3SampleSize; ++j) {
      std::swap(permutation[j], permutation[rng.UniformInt(j, n - 1)]);
      sample[j] = permutation[j];
    }
    const Sim3Match &a = matches[sample[0]], &b = matches[sample[1]],
                    &c = matches[sample[2]];
    if (!SpansPlane(a.point1_cam1, b.point1_cam1, c.point1_cam1) ||
        !SpansPlane(a.point2_cam2, b.point2_cam2, c.point2_cam2)) {
      continue;
    }
    const std::optional<Sim3d> s12 = FitSim3(matches, sample);
    if (!s12) continue;
    const int count = ScoreSim3(options, camera, *s12, matches, &inlier);
    if (count > best_count) {
      best = s12;
      best_count = count;
      std::swap(best_inlier, inlier);
      required = RequiredIterations(static_cast<double>(count) / n, options.probability,
                                    options.max_iterations);
    }
  }
  if (!best || best_count < kSim3SampleSize) return std::nullopt;

  // Refit on all inliers; keep each refit that does not lose inliers.
  for (int round = 0; round < 3; ++round) {
    const std::optional<Sim3d> refit = FitSim3(matches, TrueIndices(best_inlier));
    if (!refit) break;
    const int count = ScoreSim3(options, camera, *refit, matches, &inlier);
    if (count < best_count) break;
    const bool grew = count > best_count;
    best = refit;
    best_count = count;
    std::swap(best_inlier, inlier);
    if (!grew) break;
  }
  if (best_count < options.min_inliers) return std::nullopt;
  Sim3Result result;
  result.cam1_from_cam2 = *best;
  result.inlier = std::move(best_inlier);
  result.num_inliers = best_count;
  return result;
}

}  // namespace ptisim::slam
