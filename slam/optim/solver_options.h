#pragma once
// Internal to slam_optim (includes Ceres): the Ceres settings every problem in
// this module shares. Include only from .cc files.

#include <ceres/problem.h>
#include <ceres/solver.h>

namespace ptisim::slam::internal {

// Levenberg-Marquardt, silent, deterministic for a fixed thread count.
inline ceres::Solver::Options SolverOptions(int max_iterations,
                                            ceres::LinearSolverType linear_solver,
                                            int num_threads = 1) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = linear_solver;
  options.max_num_iterations = max_iterations;
  options.num_threads = num_threads;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

// Problem options for cost, loss and manifold objects the caller owns (they
// live in containers next to the problem instead of one heap object each).
inline ceres::Problem::Options BorrowingProblemOptions() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

// LM iterations a solve took (Ceres also lists the initial evaluation).
inline int NumIterations(const ceres::Solver::Summary& summary) {
  return summary.num_successful_steps + summary.num_unsuccessful_steps;
}

}  // namespace ptisim::slam::internal
