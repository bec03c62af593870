// Bundle adjustment after ORB-SLAM's Optimizer::LocalBundleAdjustment
// (Mur-Artal et al., T-RO 2015, Sec. VI-D): points and free keyframes are
// optimised against all their observations, fixed keyframes only anchor the
// gauge; a first run of 5 iterations with the Huber kernel, then observations
// with chi2 > 5.991 (95%, 2 dof) or negative depth are dropped and a second
// run of 10 iterations without the kernel refines the rest.
//
// Ceres: Schur complement with the points eliminated first (Triggs et al.,
// "Bundle Adjustment - A Modern Synthesis", 2000, Sec. 6.1); the reduced camera
// system is dense for a local window and sparse for a large map.

#include "slam/optim/bundle_adjustment.h"

#include <cmath>
#include <deque>

#include <ceres/loss_function.h>
#include <ceres/ordered_groups.h>

#include "slam/core/check.h"
#include "slam/optim/reprojection_cost.h"
#include "slam/optim/solver_options.h"

namespace ptisim::slam {
namespace {

// Free cameras up to which DENSE_SCHUR beats SPARSE_SCHUR (measured on
// synthetic problems of 1000 points: dense 1.4x faster at 80 cameras with
// each point in 10, sparse 1.2x faster at 120 and 1.9x at 160).
constexpr int kMaxDenseSchurCameras = 100;

// Whitened chi2 of an observation at the problem's current estimates; false
// when the point is behind the camera.
bool ObservationChi2(const internal::Pinhole& pinhole, const BaProblem& problem,
                     const BaObservation& obs, double inv_sigma2, double* chi2) {
  return internal::ReprojectionChi2(
      pinhole, problem.cam_from_world[obs.camera] * problem.points_world[obs.point],
      obs.pixel, inv_sigma2, chi2);
}

// Flags each observation that is in front of its camera and (when
// chi2_threshold is finite) below the threshold; returns the count.
int Classify(const internal::Pinhole& pinhole, const BaProblem& problem,
             double chi2_threshold, std::vector<unsigned char>* use) {
  int count = 0;
  for (size_t i = 0; i < problem.observations.size(); ++i) {
    const BaObservation& obs = problem.observations[i];
    double chi2 = 0.0;
    (*use)[i] = ObservationChi2(pinhole, problem, obs, obs.inv_sigma2, &chi2) &&
                chi2 <= chi2_threshold;
    count += (*use)[i];
  }
  return count;
}

// RMS pixel error over the flagged observations in front of their camera.
double RmsPx(const internal::Pinhole& pinhole, const BaProblem& problem,
             const std::vector<unsigned char>& use) {
  double sum_sq = 0.0;
  int count = 0;
  for (size_t i = 0; i < problem.observations.size(); ++i) {
    double error_sq = 0.0;
    if (use[i] &&
        ObservationChi2(pinhole, problem, problem.observations[i], 1.0, &error_sq)) {
      sum_sq += error_sq;
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum_sq / count) : 0.0;
}

// One Levenberg-Marquardt run over the flagged observations; points are
// optimised in place, free cameras are written back.
ceres::Solver::Summary RunSolver(const BundleAdjustmentOptions& options,
                                 const internal::Pinhole& pinhole, bool robust,
                                 int max_iterations,
                                 const std::vector<unsigned char>& use,
                                 BaProblem* problem) {
  std::vector<internal::PoseBlock> poses(problem->cam_from_world.size());
  for (size_t c = 0; c < poses.size(); ++c) {
    poses[c] = internal::ToPoseBlock(problem->cam_from_world[c]);
  }
  std::deque<internal::BaReprojectionCost> costs;
  ceres::HuberLoss huber(options.huber_delta);
  internal::PoseManifold pose_manifold;
  internal::ScaleAnchorManifold anchor_manifold;
  ceres::Problem ceres_problem(internal::BorrowingProblemOptions());
  for (size_t i = 0; i < problem->observations.size(); ++i) {
    if (!use[i]) continue;
    const BaObservation& obs = problem->observations[i];
    costs.emplace_back(pinhole, obs.pixel, obs.inv_sigma2);
    ceres_problem.AddResidualBlock(&costs.back(), robust ? &huber : nullptr,
                                   poses[obs.camera].data(),
                                   problem->points_world[obs.point].data());
  }

  // Points are eliminated first (group 0), cameras form the reduced system.
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (size_t i = 0; i < problem->points_world.size(); ++i) {
    double* point = problem->points_world[i].data();
    if (ceres_problem.HasParameterBlock(point)) ordering->AddElementToGroup(point, 0);
  }
  int num_free_cameras = 0;
  for (size_t c = 0; c < poses.size(); ++c) {
    double* pose = poses[c].data();
    if (!ceres_problem.HasParameterBlock(pose)) continue;
    const bool anchor = static_cast<int>(c) == problem->scale_anchor &&
                        !problem->camera_fixed[c] && poses[c].tail<3>().norm() > 0.0;
    if (anchor) {
      ceres_problem.SetManifold(pose, &anchor_manifold);
    } else {
      ceres_problem.SetManifold(pose, &pose_manifold);
    }
    ordering->AddElementToGroup(pose, 1);
    if (problem->camera_fixed[c]) {
      ceres_problem.SetParameterBlockConstant(pose);
    } else {
      ++num_free_cameras;
    }
  }

  ceres::Solver::Options solver_options = internal::SolverOptions(
      max_iterations,
      num_free_cameras <= kMaxDenseSchurCameras ? ceres::DENSE_SCHUR
                                                : ceres::SPARSE_SCHUR,
      options.num_threads);
  solver_options.linear_solver_ordering.reset(ordering);
  ceres::Solver::Summary summary;
  if (ceres_problem.NumResidualBlocks() > 0) {
    ceres::Solve(solver_options, &ceres_problem, &summary);
  }
  // Fixed cameras and cameras without observations stay bit for bit as given.
  for (size_t c = 0; c < poses.size(); ++c) {
    if (!problem->camera_fixed[c] && ceres_problem.HasParameterBlock(poses[c].data())) {
      problem->cam_from_world[c] = internal::FromPoseBlock(poses[c]);
    }
  }
  return summary;
}

void CheckProblem(const BaProblem& problem) {
  const int num_cameras = static_cast<int>(problem.cam_from_world.size());
  const int num_points = static_cast<int>(problem.points_world.size());
  PTISIM_CHECK(static_cast<int>(problem.camera_fixed.size()) == num_cameras);
  bool any_fixed = false;
  for (bool fixed : problem.camera_fixed) any_fixed = any_fixed || fixed;
  PTISIM_CHECK(any_fixed) << "BundleAdjust needs at least one fixed camera (gauge)";
  PTISIM_CHECK(problem.scale_anchor >= -1 && problem.scale_anchor < num_cameras)
      << "scale anchor " << problem.scale_anchor;
  for (const BaObservation& obs : problem.observations) {
    PTISIM_CHECK(obs.camera >= 0 && obs.camera < num_cameras) << "camera " << obs.camera;
    PTISIM_CHECK(obs.point >= 0 && obs.point < num_points) << "point " << obs.point;
    PTISIM_CHECK(obs.inv_sigma2 > 0.0);
  }
}

}  // namespace

bool BundleAdjustmentOptions::Check() const {
  return initial_iterations > 0 && max_iterations > 0 && num_threads > 0 &&
         std::isfinite(chi2_threshold) && chi2_threshold > 0.0 &&
         std::isfinite(huber_delta) && huber_delta > 0.0;
}

BaSummary BundleAdjust(const BundleAdjustmentOptions& options, const Camera& camera,
                       BaProblem* problem) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(camera.Check());
  PTISIM_CHECK(problem != nullptr);
  CheckProblem(*problem);
  const internal::Pinhole pinhole(camera);
  const BaProblem initial = *problem;
  BaSummary summary;

  // Observations behind their camera cannot be linearised: left out from the start.
  std::vector<unsigned char> use(problem->observations.size());
  Classify(pinhole, *problem, INFINITY, &use);
  ceres::Solver::Summary run;
  if (options.remove_outliers_and_refine) {
    run = RunSolver(options, pinhole, /*robust=*/true, options.initial_iterations, use,
                    problem);
    summary.iterations += internal::NumIterations(run);
    Classify(pinhole, *problem, options.chi2_threshold, &use);
    run = RunSolver(options, pinhole, /*robust=*/false, options.max_iterations, use,
                    problem);
  } else {
    run = RunSolver(options, pinhole, /*robust=*/true, options.max_iterations, use,
                    problem);
  }
  summary.iterations += internal::NumIterations(run);
  summary.converged = run.termination_type == ceres::CONVERGENCE;

  summary.num_inliers = Classify(pinhole, *problem, options.chi2_threshold, &use);
  summary.inlier.assign(use.begin(), use.end());
  summary.initial_rms_px = RmsPx(pinhole, initial, use);
  summary.final_rms_px = RmsPx(pinhole, *problem, use);
  return summary;
}

}  // namespace ptisim::slam
