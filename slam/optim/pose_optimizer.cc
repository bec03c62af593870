// Motion-only BA after ORB-SLAM's Optimizer::PoseOptimization (Mur-Artal,
// Montiel, Tardos, "ORB-SLAM", T-RO 2015, Sec. V-B): four rounds of ten
// Levenberg-Marquardt iterations; after each round every observation is
// classified by its chi2 at the new pose (95% of a 2-dof chi2), outliers are
// left out of the next round but tested again; the Huber kernel is dropped in
// the last round, when the outliers are gone.
//
// Speed: one Ceres problem for all rounds. An outlier's residual block stays
// in the problem and returns zero (a flag per observation), and the loss is a
// LossFunctionWrapper reset to none for the last round, so nothing is rebuilt.
// Analytic Jacobians; dense normal Cholesky on the 6-dof pose.

#include "slam/optim/pose_optimizer.h"

#include <cmath>
#include <deque>

#include <ceres/loss_function.h>

#include "slam/core/check.h"
#include "slam/optim/reprojection_cost.h"
#include "slam/optim/solver_options.h"

namespace ptisim::slam {
namespace {

// Sets active[i] to whether observation i is an inlier at the pose; returns
// the number of inliers.
int Classify(const internal::Pinhole& pinhole,
             const std::vector<PoseObservation>& observations,
             const Rigid3d& cam_from_world, double chi2_threshold,
             std::vector<unsigned char>* active) {
  int num_inliers = 0;
  for (size_t i = 0; i < observations.size(); ++i) {
    const PoseObservation& obs = observations[i];
    double chi2 = 0.0;
    const bool in_front = internal::ReprojectionChi2(
        pinhole, cam_from_world * obs.point_world, obs.pixel, obs.inv_sigma2, &chi2);
    (*active)[i] = in_front && chi2 <= chi2_threshold;
    num_inliers += (*active)[i];
  }
  return num_inliers;
}

// RMS pixel error over the flagged observations in front of the camera.
double RmsPx(const internal::Pinhole& pinhole,
             const std::vector<PoseObservation>& observations,
             const std::vector<unsigned char>& use, const Rigid3d& cam_from_world) {
  double sum_sq = 0.0;
  int count = 0;
  for (size_t i = 0; i < observations.size(); ++i) {
    double error_sq = 0.0;
    if (use[i] &&
        internal::ReprojectionChi2(pinhole, cam_from_world * observations[i].point_world,
                                   observations[i].pixel, 1.0, &error_sq)) {
      sum_sq += error_sq;
      ++count;
    }
  }
  return count > 0 ? std::sqrt(sum_sq / count) : 0.0;
}

}  // namespace

bool PoseOptimizerOptions::Check() const {
  return rounds > 0 && iterations_per_round > 0 && std::isfinite(chi2_threshold) &&
         chi2_threshold > 0.0 && std::isfinite(huber_delta) && huber_delta > 0.0 &&
         min_inliers >= 0;
}

PoseOptimizerSummary OptimizePose(const PoseOptimizerOptions& options,
                                  const Camera& camera,
                                  const std::vector<PoseObservation>& observations,
                                  Rigid3d* cam_from_world, std::vector<bool>* inlier) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(camera.Check());
  PTISIM_CHECK(cam_from_world != nullptr);
  const internal::Pinhole pinhole(camera);
  const int n = static_cast<int>(observations.size());
  const Rigid3d initial_pose = *cam_from_world;
  PoseOptimizerSummary summary;
  summary.num_observations = n;

  internal::PoseBlock pose = internal::ToPoseBlock(*cam_from_world);

  // Every observation in front of the camera starts as an inlier.
  std::vector<unsigned char> active(n);
  for (int i = 0; i < n; ++i) {
    active[i] = (initial_pose * observations[i].point_world).z() >= internal::kMinDepthM;
  }

  std::deque<internal::PoseReprojectionCost> costs;
  ceres::LossFunctionWrapper loss(new ceres::HuberLoss(options.huber_delta),
                                  ceres::TAKE_OWNERSHIP);
  internal::PoseManifold pose_manifold;
  ceres::Problem problem(internal::BorrowingProblemOptions());
  problem.AddParameterBlock(pose.data(), 7, &pose_manifold);
  for (int i = 0; i < n; ++i) {
    const PoseObservation& obs = observations[i];
    PTISIM_CHECK(obs.inv_sigma2 > 0.0) << "observation " << i;
    costs.emplace_back(pinhole, obs.point_world, obs.pixel, obs.inv_sigma2, &active[i]);
    problem.AddResidualBlock(&costs.back(), &loss, pose.data());
  }

  const ceres::Solver::Options solver_options =
      internal::SolverOptions(options.iterations_per_round, ceres::DENSE_NORMAL_CHOLESKY);
  int num_inliers = 0;
  for (int i = 0; i < n; ++i) num_inliers += active[i];
  bool classified = false;
  for (int round = 0; round < options.rounds; ++round) {
    if (num_inliers < options.min_inliers || num_inliers == 0) break;
    if (round == options.rounds - 1 && options.rounds > 1) {
      loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
    }
    ceres::Solver::Summary solver_summary;
    ceres::Solve(solver_options, &problem, &solver_summary);
    summary.iterations += internal::NumIterations(solver_summary);
    num_inliers = Classify(pinhole, observations, internal::FromPoseBlock(pose),
                           options.chi2_threshold, &active);
    classified = true;
  }

  if (classified) {
    *cam_from_world = internal::FromPoseBlock(pose);
  } else {  // too few observations: the pose is left as given
    num_inliers =
        Classify(pinhole, observations, *cam_from_world, options.chi2_threshold, &active);
  }
  summary.num_inliers = num_inliers;
  summary.initial_rms_px = RmsPx(pinhole, observations, active, initial_pose);
  summary.final_rms_px = RmsPx(pinhole, observations, active, *cam_from_world);
  if (inlier != nullptr) inlier->assign(active.begin(), active.end());
  return summary;
}

}  // namespace ptisim::slam
