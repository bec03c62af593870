// Sim(3) pose graph after ORB-SLAM's Optimizer::OptimizeEssentialGraph
// (Mur-Artal et al., T-RO 2015, Sec. VII-D), which follows Strasdat et al.,
// "Scale Drift-Aware Large Scale Monocular SLAM" (RSS 2010), Sec. IV: the
// residual of an edge is the sim(3) logarithm of S_j * S_i^-1 * j_from_i^-1
// (the inverse of g2o's EdgeSim3 error, so the same cost). Each node is
// parametrised by its log-scale, an Eigen quaternion (EigenQuaternionManifold)
// and a translation; Jacobians by automatic differentiation through Sim3Log.

#include "slam/optim/pose_graph.h"

#include <cmath>
#include <memory>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>

#include "slam/core/check.h"
#include "slam/optim/sim3_lie.h"
#include "slam/optim/solver_options.h"

namespace ptisim::slam {
namespace {

// A similarity with its scale stored as a logarithm, over any scalar type.
template <typename T>
struct LogSim3 {
  T log_scale;
  Eigen::Quaternion<T> rotation;
  Eigen::Matrix<T, 3, 1> translation;
};

template <typename T>
LogSim3<T> Compose(const LogSim3<T>& a_from_b, const LogSim3<T>& b_from_c) {
  using std::exp;
  return {a_from_b.log_scale + b_from_c.log_scale, a_from_b.rotation * b_from_c.rotation,
          exp(a_from_b.log_scale) * (a_from_b.rotation * b_from_c.translation) +
              a_from_b.translation};
}

template <typename T>
LogSim3<T> Inverse(const LogSim3<T>& a_from_b) {
  using std::exp;
  const Eigen::Quaternion<T> b_from_a_rotation = a_from_b.rotation.conjugate();
  return {-a_from_b.log_scale, b_from_a_rotation,
          -exp(-a_from_b.log_scale) * (b_from_a_rotation * a_from_b.translation)};
}

// log(S_j * S_i^-1 * i_from_j_measured).
template <typename T>
Eigen::Matrix<T, 7, 1> EdgeError(const LogSim3<T>& cam_i, const LogSim3<T>& cam_j,
                                 const LogSim3<T>& i_from_j_measured) {
  const LogSim3<T> error = Compose(Compose(cam_j, Inverse(cam_i)), i_from_j_measured);
  return Sim3Log(error.log_scale, error.rotation, error.translation);
}

LogSim3<double> ToLogSim3(const Sim3d& sim3) {
  PTISIM_CHECK(sim3.scale > 0.0) << "similarity scale " << sim3.scale;
  return {std::log(sim3.scale), sim3.rotation.normalized(), sim3.translation};
}

// Residual sqrt(weight) * EdgeError over the blocks (log-scale 1, quaternion 4,
// translation 3) of node i, then of node j.
struct EdgeFunctor {
  LogSim3<double> i_from_j_measured;
  double sqrt_weight;

  template <typename T>
  bool operator()(const T* log_scale_i, const T* rotation_i, const T* translation_i,
                  const T* log_scale_j, const T* rotation_j, const T* translation_j,
                  T* residual) const {
    using Vector3T = Eigen::Matrix<T, 3, 1>;
    const LogSim3<T> cam_i{*log_scale_i,
                           Eigen::Map<const Eigen::Quaternion<T>>(rotation_i),
                           Eigen::Map<const Vector3T>(translation_i)};
    const LogSim3<T> cam_j{*log_scale_j,
                           Eigen::Map<const Eigen::Quaternion<T>>(rotation_j),
                           Eigen::Map<const Vector3T>(translation_j)};
    const LogSim3<T> measured{T(i_from_j_measured.log_scale),
                              i_from_j_measured.rotation.cast<T>(),
                              i_from_j_measured.translation.cast<T>()};
    Eigen::Map<Eigen::Matrix<T, 7, 1>> weighted(residual);
    weighted = T(sqrt_weight) * EdgeError(cam_i, cam_j, measured);
    return true;
  }
};

double GraphCost(const PoseGraph& graph) {
  double cost = 0.0;
  for (const PoseGraphEdge& edge : graph.edges) {
    cost += 0.5 * edge.weight *
            PoseGraphResidual(graph.cam_from_world[edge.i], graph.cam_from_world[edge.j],
                              edge.j_from_i)
                .squaredNorm();
  }
  return cost;
}

void CheckGraph(const PoseGraph& graph) {
  const int num_nodes = static_cast<int>(graph.cam_from_world.size());
  PTISIM_CHECK(static_cast<int>(graph.fixed.size()) == num_nodes);
  bool any_fixed = false;
  for (bool fixed : graph.fixed) any_fixed = any_fixed || fixed;
  PTISIM_CHECK(any_fixed || num_nodes == 0) << "pose graph needs a fixed node (gauge)";
  for (const Sim3d& node : graph.cam_from_world) PTISIM_CHECK(node.scale > 0.0);
  for (const PoseGraphEdge& edge : graph.edges) {
    PTISIM_CHECK(edge.i >= 0 && edge.i < num_nodes && edge.j >= 0 && edge.j < num_nodes &&
                 edge.i != edge.j)
        << "edge " << edge.i << "-" << edge.j;
    PTISIM_CHECK(edge.weight > 0.0 && edge.j_from_i.scale > 0.0);
  }
}

}  // namespace

bool PoseGraphOptions::Check() const { return max_iterations > 0 && num_threads > 0; }

Eigen::Matrix<double, 7, 1> PoseGraphResidual(const Sim3d& cam_i_from_world,
                                              const Sim3d& cam_j_from_world,
                                              const Sim3d& j_from_i) {
  return EdgeError(ToLogSim3(cam_i_from_world), ToLogSim3(cam_j_from_world),
                   ToLogSim3(j_from_i.Inverse()));
}

PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph* graph) {
  PTISIM_CHECK(options.Check());
  PTISIM_CHECK(graph != nullptr);
  CheckGraph(*graph);
  PoseGraphSummary summary;
  summary.initial_cost = GraphCost(*graph);
  const size_t num_nodes = graph->cam_from_world.size();

  // Parameter blocks: log-scales here, rotation and translation in place.
  std::vector<double> log_scale(num_nodes);
  for (size_t k = 0; k < num_nodes; ++k) {
    log_scale[k] = std::log(graph->cam_from_world[k].scale);
    if (!graph->fixed[k]) graph->cam_from_world[k].rotation.normalize();
  }
  ceres::EigenQuaternionManifold quaternion_manifold;
  ceres::Problem::Options problem_options = internal::BorrowingProblemOptions();
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const PoseGraphEdge& edge : graph->edges) {
    Sim3d& cam_i = graph->cam_from_world[edge.i];
    Sim3d& cam_j = graph->cam_from_world[edge.j];
    auto* cost = new ceres::AutoDiffCostFunction<EdgeFunctor, 7, 1, 4, 3, 1, 4, 3>(
        new EdgeFunctor{ToLogSim3(edge.j_from_i.Inverse()), std::sqrt(edge.weight)});
    problem.AddResidualBlock(cost, nullptr, &log_scale[edge.i],
                             cam_i.rotation.coeffs().data(), cam_i.translation.data(),
                             &log_scale[edge.j], cam_j.rotation.coeffs().data(),
                             cam_j.translation.data());
  }
  for (size_t k = 0; k < num_nodes; ++k) {
    double* rotation = graph->cam_from_world[k].rotation.coeffs().data();
    if (!problem.HasParameterBlock(rotation)) continue;
    problem.SetManifold(rotation, &quaternion_manifold);
    if (graph->fixed[k]) {
      problem.SetParameterBlockConstant(&log_scale[k]);
      problem.SetParameterBlockConstant(rotation);
      problem.SetParameterBlockConstant(graph->cam_from_world[k].translation.data());
    }
  }

  if (problem.NumResidualBlocks() > 0) {
    const ceres::Solver::Options solver_options = internal::SolverOptions(
        options.max_iterations, ceres::SPARSE_NORMAL_CHOLESKY, options.num_threads);
    ceres::Solver::Summary solver_summary;
    ceres::Solve(solver_options, &problem, &solver_summary);
    summary.iterations = internal::NumIterations(solver_summary);
    summary.converged = solver_summary.termination_type == ceres::CONVERGENCE;
  }
  for (size_t k = 0; k < num_nodes; ++k) {
    // Fixed nodes and nodes without edges stay bit for bit as given.
    if (graph->fixed[k] || !problem.HasParameterBlock(&log_scale[k])) continue;
    Sim3d& node = graph->cam_from_world[k];
    node.scale = std::exp(log_scale[k]);
    node.rotation.normalize();
  }
  summary.final_cost = GraphCost(*graph);
  return summary;
}

}  // namespace ptisim::slam
