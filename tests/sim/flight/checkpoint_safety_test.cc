// Safety distance on real built scenes: the automatic checkpoint plan of the
// double-circuit tower keeps 2.5 m from all geometry (checked with the
// renderer's Embree distance query and, independently, by brute force over
// the triangles), and hand-written plans that come too close are refused
// with the point or transit named.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/render/embree_scene.h"

#include "sim/flight/flight_plan.h"
#include "sim/render/renderer.h"
#include "sim/scene/scene_builder.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/error.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::sim {
namespace {

// Exact distance from p to every triangle of the scene.
double BruteForceDistance(const Scene& scene, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Mesh& m : scene.meshes) {
    for (const Eigen::Vector3i& t : m.triangles) {
      // Every triangle, without the BVH that the Embree query prunes with.
      const Eigen::Vector3f pf = p.cast<float>();
      const Eigen::Vector3f q = ClosestPointOnTriangle(
          pf, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
      best = std::min(best, static_cast<double>((q - pf).norm()));
    }
  }
  return best;
}

// A built scene with its renderer, shared by the tests of one scene file.
struct World {
  explicit World(const std::string& path)
      : scene(BuildScene(LoadSceneSpec(path), 1)),
        renderer(std::make_unique<Renderer>(scene, Renderer::Options{})) {}
  FlightContext Context(uint64_t seed = 1) const {
    FlightContext c;
    c.scene = &scene;
    c.seed = seed;
    const Renderer* r = renderer.get();
    c.distance = [r](const Eigen::Vector3d& p, double max_m) {
      return r->DistanceToGeometry(p, max_m);
    };
    return c;
  }
  Scene scene;
  std::unique_ptr<Renderer> renderer;
};

const World& DoubleCircuit() {
  static const World* world = new World("scenes/double_circuit.yaml");
  return *world;
}

void PrintCheckpoints(const Trajectory& tr) {
  for (const Checkpoint& p : tr.checkpoints()) {
    std::printf("  %-40s [%7.2f %7.2f %6.2f] yaw %7.1f pitch %6.1f  t %6.1f-%6.1f s\n",
                p.name.c_str(), p.position.x(), p.position.y(), p.position.z(), p.yaw_deg,
                p.pitch_deg, p.arrive_s, p.leave_s);
  }
}

using testing::ExpectInputError;

TEST(CheckpointSafety, AutoPlanKeepsSafetyDistanceOnDoubleCircuit) {
  const World& w = DoubleCircuit();
  const FlightPlan plan = LoadFlightPlan("flightplans/checkpoints_double_circuit.yaml");
  ASSERT_EQ(plan.scene, "scenes/double_circuit.yaml");
  const Trajectory tr = BuildTrajectory(plan, w.Context());

  // Figure 2's targets: overview, top, the six strings, clamps, dampers,
  // body and the line view, in tour order with letters.
  std::vector<std::string> targets;
  PrintCheckpoints(tr);
  for (const Checkpoint& p : tr.checkpoints()) {
    if (!p.via) targets.push_back(p.target);
  }
  EXPECT_EQ(tr.checkpoints().front().name, "A_overview");
  EXPECT_EQ(std::count_if(targets.begin(), targets.end(),
                          [](const std::string& t) {
                            return t.rfind("insulator_", 0) == 0 &&
                                   t.find('_', 10) == std::string::npos;
                          }),
            6);
  for (const char* t : {"overview", "tower_top", "tower_body", "line_corridor"})
    EXPECT_NE(std::find(targets.begin(), targets.end(), t), targets.end()) << t;
  EXPECT_EQ(std::count_if(targets.begin(), targets.end(),
                          [](const std::string& t) {
                            return t.find("_clamp") != std::string::npos;
                          }),
            2);
  EXPECT_EQ(std::count_if(targets.begin(), targets.end(),
                          [](const std::string& t) { return t.rfind("damper", 0) == 0; }),
            2);

  // Independent check of the whole flown path, sampled every 20 ms.
  double closest = 1e9;
  std::vector<std::pair<double, Eigen::Vector3d>> samples;
  for (double t = 0.0; t <= tr.duration_s(); t += 0.02) {
    const Eigen::Vector3d p = tr.WorldFromCam(t).translation;
    const double d = w.renderer->DistanceToGeometry(p, 10.0);
    closest = std::min(closest, d);
    samples.push_back({d, p});
  }
  std::printf("  %zu points, %.1f s, closest approach %.3f m (Embree)\n",
              tr.checkpoints().size(), tr.duration_s(), closest);
  EXPECT_GE(closest, 2.5);
  // Brute force over all triangles at the 20 closest samples and every hover point.
  std::partial_sort(samples.begin(), samples.begin() + 20, samples.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  for (int i = 0; i < 20; ++i) {
    const double exact = BruteForceDistance(w.scene, samples[i].second);
    EXPECT_GE(exact, 2.5);
    EXPECT_NEAR(exact, samples[i].first, 1e-3);
  }
  for (const Checkpoint& p : tr.checkpoints())
    EXPECT_GE(BruteForceDistance(w.scene, p.position), 2.5) << p.name;
}

// A detour keeps the structure in view: every pass point aims at a point
// between the targets of the checkpoints before and after it, so its optical
// axis lies on the arc between the two directions (the angles from the axis
// to each add up to the angle between them). Halving the two points' yaw and
// pitch instead turned the camera 51-54 deg away from both targets on the
// climb over the tower top (tower top -> first string): 22 s of distant
// ground, over which the SLAM's scale grew by 20-30 %.
TEST(CheckpointSafety, PassPointsAimBetweenTheTargetsTheyJoin) {
  const World& w = DoubleCircuit();
  const FlightPlan plan = LoadFlightPlan("flightplans/checkpoints_double_circuit.yaml");
  const Trajectory tr = BuildTrajectory(plan, w.Context());
  const std::vector<Checkpoint>& points = tr.checkpoints();
  const auto angle_deg = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 /
           M_PI;
  };
  int vias = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].via) continue;
    size_t before = i, after = i;
    while (points[before].via) --before;  // the first point is never a pass point
    while (points[after].via) ++after;    // nor the last
    ASSERT_TRUE(points[before].look_at && points[after].look_at) << points[i].name;
    ++vias;
    const slam::Rigid3d pose = tr.WorldFromCam(points[i].arrive_s);
    const Eigen::Vector3d axis = pose.rotation * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d to_before = *points[before].look_at - pose.translation;
    const Eigen::Vector3d to_after = *points[after].look_at - pose.translation;
    const double off_before = angle_deg(axis, to_before);
    const double off_after = angle_deg(axis, to_after);
    const double between = angle_deg(to_before, to_after);
    std::printf("  %-34s %5.1f + %5.1f deg off the targets, %5.1f apart\n",
                points[i].name.c_str(), off_before, off_after, between);
    EXPECT_NEAR(off_before + off_after, between, 0.1) << points[i].name;
  }
  EXPECT_GT(vias, 0);  // the plan climbs over the tower top at least once
}

TEST(CheckpointSafety, PointTooCloseIsRefusedByName) {
  const World& w = DoubleCircuit();
  // insulator_0 hangs from the lowest left crossarm tip, about [-3.6, 0, 21.2].
  const FlightPlan plan = ParseFlightPlan(R"(type: checkpoint
points:
  - {name: west_far, position: [-12, -6, 21], look_at: [-3.6, 0, 21.2]}
  - {name: too_close, position: [-5.0, -1, 21.2], look_at: [-3.6, 0, 21.2]}
)",
                                          "close.yaml");
  ExpectInputError(
      [&] { BuildTrajectory(plan, w.Context()); },
      {"close.yaml:4", "points[1]", "checkpoint 'too_close'", "safety distance 2.5 m"});
}

TEST(CheckpointSafety, TransitThroughTheTowerIsRefusedWithTheTime) {
  const World& w = DoubleCircuit();
  const FlightPlan plan = ParseFlightPlan(R"(type: checkpoint
speed_mps: 2
points:
  - {name: west, position: [-12, 0, 15], look_at: [0, 0, 15]}
  - {name: east, position: [12, 0, 15], look_at: [0, 0, 15]}
)",
                                          "through.yaml");
  ExpectInputError([&] { BuildTrajectory(plan, w.Context()); },
                   {"through.yaml:5", "transit from 'west' to 'east'",
                    "t = ", "closer than the safety distance 2.5 m"});
  // The same points flown around the tower pass.
  const FlightPlan around = ParseFlightPlan(R"(type: checkpoint
points:
  - {name: west, position: [-12, 0, 15], look_at: [0, 0, 15]}
  - {name: south, position: [0, -12, 15], look_at: [0, 0, 15]}
  - {name: east, position: [12, 0, 15], look_at: [0, 0, 15]}
)",
                                            "around.yaml");
  EXPECT_EQ(BuildTrajectory(around, w.Context()).checkpoints().size(), 3u);
}

TEST(CheckpointSafety, PerturbationsAreCheckedToo) {
  const World& w = DoubleCircuit();
  // A hover 2.8 m from the tower body passes still, and fails once wind
  // pushes it towards the tower.
  const std::string base = R"(type: checkpoint
points:
  - {name: near_body, position: [0, -5.3, 12], look_at: [0, 0, 12], hover_s: 20}
)";
  const FlightPlan still = ParseFlightPlan(base, "still.yaml");
  const Trajectory ok = BuildTrajectory(still, w.Context());
  const double d = w.renderer->DistanceToGeometry(ok.WorldFromCam(0.0).translation, 10.0);
  ASSERT_GT(d, 2.5);
  ASSERT_LT(d, 3.5);
  const FlightPlan windy = ParseFlightPlan(
      base + "perturbations:\n  wind: {drift_mps: [0, 0.2, 0], ramp_s: 2}\n",
      "windy.yaml");
  ExpectInputError([&] { BuildTrajectory(windy, w.Context()); },
                   {"windy.yaml:3", "checkpoint 'near_body'", "t = "});
}

TEST(CheckpointSafety, AutoPlanOnMiniatureUsesScaledSafetyDistance) {
  const World w("scenes/miniature_t_tower.yaml");
  EXPECT_NEAR(DefaultSafetyDistance(w.scene), 0.6, 1e-3);  // 2.5 m x 2.4 m / 10 m
  const FlightPlan plan = ParseFlightPlan("type: checkpoint\nauto: true\n", "mini.yaml");
  const Trajectory tr = BuildTrajectory(plan, w.Context());
  PrintCheckpoints(tr);
  EXPECT_GE(tr.checkpoints().size(),
            10u);  // 7 strings, clamps, overview, top, body, line
  double closest = 1e9;
  for (double t = 0.0; t <= tr.duration_s(); t += 0.02)
    closest = std::min(
        closest, w.renderer->DistanceToGeometry(tr.WorldFromCam(t).translation, 5.0));
  std::printf("  %zu points, %.1f s, closest approach %.3f m (Embree)\n",
              tr.checkpoints().size(), tr.duration_s(), closest);
  EXPECT_GE(closest, 0.6);
  // The shipped miniature plans keep that distance as well (orbits and
  // hand-held sweeps are not checked unless safety_distance_m is set).
  for (const char* name : {"circumvolant", "rapid_rotation", "handheld_against_sun"}) {
    const FlightPlan p =
        LoadFlightPlan(std::string("flightplans/") + name + ".yaml",
                       {slam::ParseOverride("plan.safety_distance_m=0.6")});
    const Trajectory t = BuildTrajectory(p, w.Context());
    double near = 1e9;
    for (double s = 0.0; s <= t.duration_s(); s += 0.02)
      near = std::min(near,
                      w.renderer->DistanceToGeometry(t.WorldFromCam(s).translation, 5.0));
    std::printf("  %s: closest approach %.3f m\n", name, near);
    EXPECT_GE(near, 0.6);
  }
}

}  // namespace
}  // namespace ptisim::sim
