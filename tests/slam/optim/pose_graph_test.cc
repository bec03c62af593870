#include "slam/optim/pose_graph.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "slam/optim/sim3_lie.h"
#include "tests/slam/optim/synthetic_scene.h"

namespace ptisim::slam {
namespace {

constexpr int kNumNodes = 24;

// True keyframes on a circle of radius 10 m, looking at its centre.
std::vector<Sim3d> TrueLoop() {
  std::vector<Sim3d> nodes;
  for (int k = 0; k < kNumNodes; ++k) {
    const double a = 2 * M_PI * k / kNumNodes;
    const Rigid3d cam_from_world =
        LookAt({10 * std::cos(a), 10 * std::sin(a), 1.0 + 0.2 * std::sin(3 * a)},
               Eigen::Vector3d(0, 0, 1))
            .Inverse();
    nodes.emplace_back(1.0, cam_from_world.rotation, cam_from_world.translation);
  }
  return nodes;
}

Eigen::Vector3d Centre(const Sim3d& cam_from_world) {
  return cam_from_world.Inverse().translation;
}

// Odometry edges k -> k+1 corrupted by `drift` (applied in frame k+1), plus a
// true loop edge last -> first; nodes initialised by chaining the odometry.
PoseGraph DriftingLoop(const std::vector<Sim3d>& truth, const Sim3d& drift) {
  PoseGraph graph;
  graph.cam_from_world.push_back(truth[0]);
  graph.fixed.assign(truth.size(), false);
  graph.fixed[0] = true;
  for (int k = 0; k + 1 < kNumNodes; ++k) {
    const Sim3d measured = drift * (truth[k + 1] * truth[k].Inverse());
    graph.edges.push_back({k, k + 1, measured, 1.0});
    graph.cam_from_world.push_back(measured * graph.cam_from_world.back());
  }
  graph.edges.push_back(
      {kNumNodes - 1, 0, truth[0] * truth[kNumNodes - 1].Inverse(), 1.0});
  return graph;
}

TEST(PoseGraphResidual, IsTheLogOfALeftPerturbation) {
  const std::vector<Sim3d> truth = TrueLoop();
  const Sim3d j_from_i = truth[3] * truth[2].Inverse();
  EXPECT_LT(PoseGraphResidual(truth[2], truth[3], j_from_i).norm(), 1e-12);
  Vector7d xi;
  xi << 0.02, -0.01, 0.03, 0.1, 0.2, -0.05, 0.04;
  const Vector7d r = PoseGraphResidual(truth[2], Sim3Exp(xi) * truth[3], j_from_i);
  EXPECT_LT((r - xi).norm(), 1e-12);
}

TEST(OptimizePoseGraph, ConsistentGraphStaysPut) {
  const std::vector<Sim3d> truth = TrueLoop();
  PoseGraph graph;
  graph.cam_from_world = truth;
  graph.fixed.assign(truth.size(), false);
  graph.fixed[0] = true;
  for (int k = 0; k < kNumNodes; ++k) {
    for (int step : {1, 3}) {
      const int j = (k + step) % kNumNodes;
      graph.edges.push_back({k, j, truth[j] * truth[k].Inverse(), 1.0});
    }
  }
  const PoseGraphSummary summary = OptimizePoseGraph(PoseGraphOptions(), &graph);
  EXPECT_LT(summary.initial_cost, 1e-20);
  EXPECT_LT(summary.final_cost, 1e-20);
  for (int k = 0; k < kNumNodes; ++k) {
    EXPECT_NEAR(graph.cam_from_world[k].scale, 1.0, 1e-10);
    EXPECT_LT((graph.cam_from_world[k].translation - truth[k].translation).norm(), 1e-9);
    EXPECT_LT(graph.cam_from_world[k].rotation.angularDistance(truth[k].rotation), 1e-9);
  }
}

TEST(OptimizePoseGraph, CorrectsRigidDriftAlongALoop) {
  const std::vector<Sim3d> truth = TrueLoop();
  Rng rng(1);
  const Sim3d drift(1.0, testing::RandomRotation(0.4 * M_PI / 180.0, &rng),
                    Eigen::Vector3d(0.03, -0.02, 0.04));
  PoseGraph graph = DriftingLoop(truth, drift);
  const int last = kNumNodes - 1;
  const double initial_error =
      (Centre(graph.cam_from_world[last]) - Centre(truth[last])).norm();
  const PoseGraphSummary summary = OptimizePoseGraph(PoseGraphOptions(), &graph);
  const double final_error =
      (Centre(graph.cam_from_world[last]) - Centre(truth[last])).norm();
  EXPECT_GT(initial_error, 1.0);
  EXPECT_LT(final_error, 0.1 * initial_error);
  EXPECT_LT(summary.final_cost, 0.1 * summary.initial_cost);
  // The fixed node has not moved at all.
  EXPECT_EQ(std::memcmp(graph.cam_from_world[0].translation.data(),
                        truth[0].translation.data(), 3 * sizeof(double)),
            0);
  EXPECT_EQ(graph.cam_from_world[0].scale, truth[0].scale);
}

TEST(OptimizePoseGraph, CorrectsScaleDriftWithSim3) {
  const std::vector<Sim3d> truth = TrueLoop();
  // Monocular scale drift: every odometry step shrinks the map by 3%.
  const Sim3d drift(1.03, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  PoseGraph graph = DriftingLoop(truth, drift);
  const int last = kNumNodes - 1;
  const double initial_log_scale = std::log(graph.cam_from_world[last].scale);
  const double initial_error =
      (Centre(graph.cam_from_world[last]) - Centre(truth[last])).norm();
  OptimizePoseGraph(PoseGraphOptions(), &graph);
  const double final_log_scale = std::log(graph.cam_from_world[last].scale);
  const double final_error =
      (Centre(graph.cam_from_world[last]) - Centre(truth[last])).norm();
  EXPECT_NEAR(initial_log_scale, (kNumNodes - 1) * std::log(1.03), 1e-12);
  // The loop's log-scale mismatch spreads over all N edges: 1/N of it is left.
  EXPECT_LT(std::abs(final_log_scale), 1.5 * std::abs(initial_log_scale) / kNumNodes);
  EXPECT_LT(final_error, 0.2 * initial_error);
}

TEST(OptimizePoseGraph, IsDeterministic) {
  const std::vector<Sim3d> truth = TrueLoop();
  Rng rng(2);
  const Sim3d drift(1.01, testing::RandomRotation(0.3 * M_PI / 180.0, &rng),
                    Eigen::Vector3d(0.02, 0.01, -0.03));
  PoseGraph a = DriftingLoop(truth, drift);
  PoseGraph b = a;
  OptimizePoseGraph(PoseGraphOptions(), &a);
  OptimizePoseGraph(PoseGraphOptions(), &b);
  for (int k = 0; k < kNumNodes; ++k) {
    EXPECT_EQ(a.cam_from_world[k].scale, b.cam_from_world[k].scale);
    EXPECT_EQ(
        std::memcmp(a.cam_from_world[k].rotation.coeffs().data(),
                    b.cam_from_world[k].rotation.coeffs().data(), 4 * sizeof(double)),
        0);
    EXPECT_EQ(std::memcmp(a.cam_from_world[k].translation.data(),
                          b.cam_from_world[k].translation.data(), 3 * sizeof(double)),
              0);
  }
}

}  // namespace
}  // namespace ptisim::slam
