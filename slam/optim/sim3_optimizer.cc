// Sim(3) refinement after ORB-SLAM's Optimizer::OptimizeSim3 (Mur-Artal et al.,
// T-RO 2015, Sec. VII-B): one similarity S12 = cam1_from_cam2 and, per match,
// two reprojection residuals with a Huber kernel of sqrt(10): point 2 mapped by
// S12 into image 1 and point 1 mapped by S12^-1 into image 2 (g2o's
// EdgeSim3ProjectXYZ and EdgeInverseSim3ProjectXYZ). Five iterations, then
// matches with chi2 > 10 in either image are removed and the rest refined.
// Parameters: log-scale, Eigen quaternion (EigenQuaternionManifold),
// translation; Jacobians by automatic differentiation. Unlike ORB-SLAM, the
// scale is held at the input when reprojection cannot observe it (camera
// centres nearly coinciding), instead of letting the solver wander.

#include "slam/optim/sim3_optimizer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include "slam/core/check.h"
#include "slam/optim/reprojection_cost.h"
#include "slam/optim/solver_options.h"

namespace ptisim::slam {
namespace {

// Whitened residual of one point through S12 (forward: point in camera 2
// observed in image 1) or through S12^-1 (inverse: camera 1 into image 2).
struct Sim3ReprojectionFunctor {
  internal::Pinhole pinhole;
  Eigen::Vector3d point;
  Eigen::Vector2d pixel;
  double sqrt_info;
  bool inverse;

  template <typename T>
  bool operator()(const T* log_scale, const T* rotation_coeffs, const T* translation,
                  T* residual) const {
    using std::exp;
    using Vector3T = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Eigen::Quaternion<T>> rotation(rotation_coeffs);
    const Eigen::Map<const Vector3T> t(translation);
    const Vector3T x = point.cast<T>();
    const Vector3T p = inverse
                           ? Vector3T(exp(-*log_scale) * (rotation.conjugate() * (x - t)))
                           : Vector3T(exp(*log_scale) * (rotation * x) + t);
    if (p.z() < T(internal::kMinDepthM)) return false;
    const Eigen::Matrix<T, 2, 1> uv = pinhole.Project(p);
    residual[0] = T(sqrt_info) * (uv.x() - T(pixel.x()));
    residual[1] = T(sqrt_info) * (uv.y() - T(pixel.y()));
    return true;
  }
};

// Squared pixel errors of a match in image 1 and image 2; false if a point
// lands behind a camera.
bool MatchErrors(const internal::Pinhole& pinhole, const Sim3d& cam1_from_cam2,
                 const Sim3Match& match, double* error1_sq, double* error2_sq) {
  return internal::ReprojectionChi2(pinhole, cam1_from_cam2 * match.point2_cam2,
                                    match.pixel1, 1.0, error1_sq) &&
         internal::ReprojectionChi2(pinhole, cam1_from_cam2.Inverse() * match.point1_cam1,
                                    match.pixel2, 1.0, error2_sq);
}

// Flags matches consistent in both images (chi2 <= threshold); returns count.
int Classify(const internal::Pinhole& pinhole, const std::vector<Sim3Match>& matches,
             const Sim3d& cam1_from_cam2, double chi2_threshold,
             std::vector<unsigned char>* use) {
  int count = 0;
  for (size_t i = 0; i < matches.size(); ++i) {
    double e1 = 0.0, e2 = 0.0;
    (*use)[i] = MatchErrors(pinhole, cam1_from_cam2, matches[i], &e1, &e2) &&
                e1 / matches[i].sigma2_1_px2 <= chi2_threshold &&
                e2 / matches[i].sigma2_2_px2 <= chi2_threshold;
    count += (*use)[i];
  }
  return count;
}

// RMS pixel error over both images of the flagged matches.
double RmsPx(const internal::Pinhole& pinhole, const std::vector<Sim3Match>& matches,
             const std::vector<unsigned char>& use, const Sim3d& cam1_from_cam2) {
  double sum_sq = 0.0;
  int count = 0;
  for (size_t i = 0; i < matches.size(); ++i) {
    double e1 = 0.0, e2 = 0.0;
    if (use[i] && MatchErrors(pinhole, cam1_from_cam2, matches[i], &e1, &e2)) {
      sum_sq += e1 + e2;
      count += 2;
    }
  }
  return count > 0 ? std::sqrt(sum_sq / count) : 0.0;
}

// One LM run over the flagged matches; updates the parameter blocks.
int RunSolver(const Sim3OptimizerOptions& options, const internal::Pinhole& pinhole,
              const std::vector<Sim3Match>& matches,
              const std::vector<unsigned char>& use, int max_iterations, bool fix_scale,
              double* log_scale, Eigen::Quaterniond* rotation,
              Eigen::Vector3d* translation) {
  ceres::HuberLoss huber(options.huber_delta);
  ceres::EigenQuaternionManifold quaternion_manifold;
  ceres::Problem::Options problem_options = internal::BorrowingProblemOptions();
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  using Cost = ceres::AutoDiffCostFunction<Sim3ReprojectionFunctor, 2, 1, 4, 3>;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!use[i]) continue;
    const Sim3Match& m = matches[i];
    for (const bool inverse : {false, true}) {
      auto* functor =
          inverse ? new Sim3ReprojectionFunctor{pinhole, m.point1_cam1, m.pixel2,
                                                1.0 / std::sqrt(m.sigma2_2_px2), true}
                  : new Sim3ReprojectionFunctor{pinhole, m.point2_cam2, m.pixel1,
                                                1.0 / std::sqrt(m.sigma2_1_px2), false};
      problem.AddResidualBlock(new Cost(functor), &huber, log_scale,
                               rotation->coeffs().data(), translation->data());
    }
  }
  if (problem.NumResidualBlocks() == 0) return 0;
  problem.SetManifold(rotation->coeffs().data(), &quaternion_manifold);
  if (fix_scale) problem.SetParameterBlockConstant(log_scale);
  ceres::Solver::Summary summary;
  ceres::Solve(internal::SolverOptions(max_iterations, ceres::DENSE_NORMAL_CHOLESKY),
               &problem, &summary);
  rotation->normalize();
  return internal::NumIterations(summary);
}

// True when the camera centres are too close, against the scene depth, for
// reprojection to observe the scale (the centre of camera 2 in camera 1 is the
// translation of cam1_from_cam2).
bool ScaleUnobservable(const Sim3OptimizerOptions& options,
                       const std::vector<Sim3Match>& matches,
                       const Sim3d& cam1_from_cam2) {
  if (matches.empty()) return false;
  std::vector<double> depths;
  depths.reserve(matches.size());
  for (const Sim3Match& m : matches) depths.push_back(m.point1_cam1.z());
  const auto middle = depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2);
  std::nth_element(depths.begin(), middle, depths.end());
  return cam1_from_cam2.translation.norm() < options.min_baseline_ratio * *middle;
}

// The two LM runs of ORB-SLAM around outlier removal, from `initial`. On
// failure the summary says so and `result` is untouched.
Sim3OptimizerSummary Refine(const Sim3OptimizerOptions& options,
                            const internal::Pinhole& pinhole,
                            const std::vector<Sim3Match>& matches, const Sim3d& initial,
                            bool fix_scale, Sim3d* result) {
  Sim3OptimizerSummary summary;
  double log_scale = std::log(initial.scale);
  Eigen::Quaterniond rotation = initial.rotation.normalized();
  Eigen::Vector3d translation = initial.translation;
  const auto current = [&] { return Sim3d(std::exp(log_scale), rotation, translation); };

  // Matches that project behind a camera cannot be linearised: out from the start.
  std::vector<unsigned char> use(matches.size());
  Classify(pinhole, matches, initial, INFINITY, &use);
  summary.iterations +=
      RunSolver(options, pinhole, matches, use, options.initial_iterations, fix_scale,
                &log_scale, &rotation, &translation);
  const int num_before = static_cast<int>(std::count(use.begin(), use.end(), 1));
  const int num_kept =
      Classify(pinhole, matches, current(), options.chi2_threshold, &use);
  if (num_kept < options.min_inliers) {
    summary.inlier.assign(matches.size(), false);
    return summary;
  }
  // ORB-SLAM refines with 10 iterations when it removed outliers, else 5.
  const int refine_iterations =
      num_kept < num_before ? options.refine_iterations : options.initial_iterations;
  summary.iterations += RunSolver(options, pinhole, matches, use, refine_iterations,
                                  fix_scale, &log_scale, &rotation, &translation);

  *result = current();
  if (fix_scale) result->scale = initial.scale;  // exp(log(s)) need not be s
  summary.success = true;
  summary.num_inliers = Classify(pinhole, matches, *result, options.chi2_threshold, &use);
  summary.inlier.assign(use.begin(), use.end());
  summary.initial_rms_px = RmsPx(pinhole, matches, use, initial);
  summary.final_rms_px = RmsPx(pinhole, matches, use, *result);
  return summary;
}

}  // namespace

bool Sim3OptimizerOptions::Check() const {
  return initial_iterations > 0 && refine_iterations > 0 && min_inliers >= 0 &&
         std::isfinite(chi2_threshold) && chi2_threshold > 0.0 &&
         std::isfinite(huber_delta) && huber_delta > 0.0 && min_baseline_ratio >= 0.0 &&
         max_scale_ratio > 1.0;
}

Sim3OptimizerSummary OptimizeSim3(const Sim3OptimizerOptions& options,
                                  const Camera& camera,
                                  const std::vector<Sim3Match>& matches,
                                  Sim3d* cam1_from_cam2) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(camera.Check());
  PTISIM_CHECK(cam1_from_cam2 != nullptr && cam1_from_cam2->scale > 0.0);
  for (const Sim3Match& m : matches)
    PTISIM_CHECK(m.sigma2_1_px2 > 0 && m.sigma2_2_px2 > 0);
  const internal::Pinhole pinhole(camera);
  const Sim3d initial = *cam1_from_cam2;

  const bool hold = options.fix_scale || ScaleUnobservable(options, matches, initial);
  Sim3d refined = initial;
  Sim3OptimizerSummary summary =
      Refine(options, pinhole, matches, initial, hold, &refined);
  const bool wandered =
      summary.success && std::abs(std::log(refined.scale / initial.scale)) >
                             std::log(options.max_scale_ratio);
  if (!hold && wandered)
    summary = Refine(options, pinhole, matches, initial, true, &refined);
  if (summary.success) *cam1_from_cam2 = refined;
  summary.scale_held = !options.fix_scale && (hold || wandered);
  return summary;
}

}  // namespace ptisim::slam
