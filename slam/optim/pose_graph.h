#pragma once
// Sim(3) pose-graph optimisation: ORB-SLAM's essential-graph optimisation
// after a loop closure (Mur-Artal et al., T-RO 2015, Sec. VII-D; Strasdat et
// al., RSS 2010). Each node is a keyframe's cam_from_world similarity with its
// own scale, so monocular scale drift along the loop is corrected too.

#include <vector>

#include "slam/core/transform.h"

namespace ptisim::slam {

// A measured relative similarity between nodes i and j.
struct PoseGraphEdge {
  int i = 0;            // first node
  int j = 0;            // second node
  Sim3d j_from_i;       // measured S_j * S_i^-1
  double weight = 1.0;  // information weight of the 7-vector residual (1 in ORB-SLAM)
};

struct PoseGraph {
  std::vector<Sim3d> cam_from_world;  // node estimates (optimised unless fixed)
  std::vector<bool> fixed;            // one per node; at least one true (the gauge)
  std::vector<PoseGraphEdge> edges;   // relative measurements
};

struct PoseGraphOptions {
  int max_iterations = 20;  // LM iterations (ORB-SLAM: 20)
  int num_threads = 1;      // Ceres threads
  // True when the counts are positive.
  bool Check() const;
};

struct PoseGraphSummary {
  double initial_cost = 0.0;  // 1/2 sum weight |log(S_j S_i^-1 j_from_i^-1)|^2 before
  double final_cost = 0.0;    // the same after
  int iterations = 0;         // LM iterations
  bool converged = false;     // stopped on a convergence tolerance
};

// Optimises the free nodes of `graph` in place, minimising for every edge the
// weighted squared sim(3) logarithm of S_j * S_i^-1 * j_from_i^-1 (zero when
// the nodes agree with the measurement). Deterministic.
PoseGraphSummary OptimizePoseGraph(const PoseGraphOptions& options, PoseGraph* graph);

// The 7-vector residual of one edge at the given node estimates, unweighted:
// (rotation vector, translation part, log-scale) of S_j * S_i^-1 * j_from_i^-1.
Eigen::Matrix<double, 7, 1> PoseGraphResidual(const Sim3d& cam_i_from_world,
                                              const Sim3d& cam_j_from_world,
                                              const Sim3d& j_from_i);

}  // namespace ptisim::slam
