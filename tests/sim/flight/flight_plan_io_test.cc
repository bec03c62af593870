// Plan files: the four shipped plans load and build, fields and overrides are
// read, and malformed or out-of-range input names file, line and field.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/flight/flight_plan.h"
#include "slam/core/error.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::sim {
namespace {

using testing::ExpectInputError;

constexpr const char* kOrbit = R"(type: circumvolant
radius_m: 3.0
altitude_m: 1.7
duration_s: 60
gimbal:
  look_at: [0.0, 0.0, 1.35]
)";

TEST(FlightPlanIo, ShippedPlansLoad) {
  for (const char* name : {"circumvolant", "rapid_rotation", "handheld_against_sun",
                           "checkpoints_double_circuit"}) {
    const FlightPlan plan = LoadFlightPlan(std::string("flightplans/") + name + ".yaml");
    EXPECT_EQ(plan.name, name);
    EXPECT_DOUBLE_EQ(plan.camera.rate_hz, 20.0);
    EXPECT_FALSE(plan.scene.empty()) << name;
  }
  const FlightPlan orbit = LoadFlightPlan("flightplans/circumvolant.yaml");
  EXPECT_EQ(orbit.type, "circumvolant");
  EXPECT_EQ(orbit.scene, "scenes/miniature_t_tower.yaml");
  EXPECT_DOUBLE_EQ(orbit.circumvolant.radius_m, 3.0);
  EXPECT_DOUBLE_EQ(orbit.circumvolant.look_at.z(), 1.35);
  const FlightPlan checkpoints =
      LoadFlightPlan("flightplans/checkpoints_double_circuit.yaml");
  EXPECT_TRUE(checkpoints.checkpoint.auto_generate);
  EXPECT_EQ(checkpoints.scene, "scenes/double_circuit.yaml");
  EXPECT_DOUBLE_EQ(checkpoints.safety_distance_m, 2.5);
}

TEST(FlightPlanIo, ShippedPlansWithoutSceneBuild) {
  const Trajectory orbit =
      BuildTrajectory(LoadFlightPlan("flightplans/circumvolant.yaml"), {});
  EXPECT_DOUBLE_EQ(orbit.duration_s(), 60.0);
  EXPECT_EQ(orbit.FrameCount(), 1200);
  const Trajectory rapid =
      BuildTrajectory(LoadFlightPlan("flightplans/rapid_rotation.yaml"), {});
  EXPECT_EQ(rapid.perturbations().bursts().size(), 4u);
  const Trajectory hand =
      BuildTrajectory(LoadFlightPlan("flightplans/handheld_against_sun.yaml"), {});
  EXPECT_DOUBLE_EQ(hand.duration_s(), 30.0);
  // Faces east from the west side (README: the sun must be in the east).
  const slam::Rigid3d pose = hand.WorldFromCam(15.0);
  EXPECT_LT(pose.translation.x(), -3.9);
  EXPECT_GT((pose.rotation * Eigen::Vector3d::UnitZ()).x(), 0.9);
}

TEST(FlightPlanIo, OverridesReplaceFields) {
  const FlightPlan p = LoadFlightPlan(
      "flightplans/circumvolant.yaml",
      {slam::ParseOverride("plan.radius_m=3.5"),
       slam::ParseOverride("plan.camera.rate_hz=30"),
       slam::ParseOverride("plan.gimbal.look_at=[0, 0, 1.0]"),
       slam::ParseOverride("scene.tower.panels=3")});  // other prefixes are ignored
  EXPECT_DOUBLE_EQ(p.circumvolant.radius_m, 3.5);
  EXPECT_DOUBLE_EQ(p.camera.rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(p.circumvolant.look_at.z(), 1.0);
  ExpectInputError(
      [] {
        LoadFlightPlan("flightplans/circumvolant.yaml",
                       {slam::ParseOverride("plan.radius_m=-2")});
      },
      {"flightplans/circumvolant.yaml", "radius_m", "outside"});
}

TEST(FlightPlanIo, MalformedValueNamesFileLineAndField) {
  ExpectInputError(
      [] { ParseFlightPlan("type: circumvolant\nradius_m: wide\n", "bad.yaml"); },
      {"bad.yaml:2", "radius_m", "number"});
  ExpectInputError(
      [] {
        ParseFlightPlan("type: circumvolant\ngimbal:\n  look_at: [0, 0]\n", "g.yaml");
      },
      {"g.yaml:3", "gimbal.look_at", "three numbers"});
  ExpectInputError(
      [] {
        ParseFlightPlan(std::string(kOrbit) +
                            "perturbations:\n  bursts:\n"
                            "    - {start_s: 3, yaw_rate_dps: fast}\n",
                        "b.yaml");
      },
      {"b.yaml:9", "perturbations.bursts[0].yaw_rate_dps", "number"});
  ExpectInputError(
      [] {
        ParseFlightPlan(
            "type: checkpoint\npoints:\n  - {name: A, position: [0, 0, 5], "
            "yaw_deg: 0}\n  - {name: B, yaw_deg: 0}\n",
            "p.yaml");
      },
      {"p.yaml:4", "points[1].position", "missing"});
}

TEST(FlightPlanIo, OutOfRangeAndInconsistentFieldsAreRefused) {
  ExpectInputError([] { ParseFlightPlan("type: circumvolant\nlaps: -1\n", "r.yaml"); },
                   {"r.yaml:2", "laps", "outside"});
  ExpectInputError(
      [] {
        ParseFlightPlan("type: circumvolant\ncamera: {rate_hz: 20, exposure_s: 0.08}\n",
                        "e.yaml");
      },
      {"e.yaml:2", "camera.exposure_s", "frame period"});
  ExpectInputError(
      [] {
        ParseFlightPlan("type: circumvolant\nspeed_mps: 1\nduration_s: 30\n", "s.yaml");
      },
      {"s.yaml:3", "duration_s", "not both"});
  ExpectInputError(
      [] { ParseFlightPlan("type: circumvolant\nduration_s: 4\nramp_s: 3\n", "m.yaml"); },
      {"m.yaml:3", "ramp_s", "ramps"});
  ExpectInputError(
      [] { ParseFlightPlan("type: circumvolant\ndirection: up\n", "d.yaml"); },
      {"d.yaml:2", "direction", "ccw, cw"});
  ExpectInputError(
      [] {
        ParseFlightPlan(
            "type: circumvolant\ngimbal: {look_at: [0, 0, 1], pitch_deg: -10}\n",
            "g2.yaml");
      },
      {"g2.yaml:2", "gimbal.pitch_deg", "not both"});
  ExpectInputError([] { ParseFlightPlan("type: orbit\n", "t.yaml"); },
                   {"t.yaml:1", "type", "circumvolant"});
  ExpectInputError([] { ParseFlightPlan("radius_m: 3\n", "n.yaml"); },
                   {"n.yaml", "type", "missing"});
}

TEST(FlightPlanIo, UnknownFieldsAreRefused) {
  ExpectInputError(
      [] { ParseFlightPlan(std::string(kOrbit) + "radus_m: 3\n", "u.yaml"); },
      {"u.yaml:7", "radus_m", "unknown field"});
  // Fields of another plan type are unknown here.
  ExpectInputError(
      [] { ParseFlightPlan(std::string(kOrbit) + "amplitude_m: 1\n", "x.yaml"); },
      {"x.yaml:7", "amplitude_m", "unknown field"});
  ExpectInputError(
      [] {
        ParseFlightPlan(std::string(kOrbit) + "perturbations:\n  jitter: {sigma: 1}\n",
                        "j.yaml");
      },
      {"j.yaml:8", "perturbations.jitter.sigma", "unknown field"});
}

TEST(FlightPlanIo, SyntaxErrorAndMissingFileAreNamed) {
  ExpectInputError(
      [] { ParseFlightPlan("type: circumvolant\nradius_m: [3\n", "y.yaml"); },
      {"y.yaml:", "syntax"});
  ExpectInputError([] { LoadFlightPlan("flightplans/no_such_plan.yaml"); },
                   {"flightplans/no_such_plan.yaml", "cannot open"});
}

TEST(FlightPlanIo, BurstOutsideThePlanIsRefusedAtItsLine) {
  const FlightPlan plan = ParseFlightPlan(
      std::string(kOrbit) +
          "perturbations:\n  bursts:\n    - {start_s: 59.5, yaw_rate_dps: 90}\n",
      "late.yaml");
  ExpectInputError([&] { BuildTrajectory(plan, {}); },
                   {"late.yaml:9", "perturbations.bursts[0]", "outside the plan"});
  const FlightPlan crowded =
      ParseFlightPlan(std::string(kOrbit) +
                          "perturbations:\n  random_bursts: {count: 40, duration_s: 2}\n",
                      "crowded.yaml");
  ExpectInputError([&] { BuildTrajectory(crowded, {}); },
                   {"crowded.yaml:8", "random_bursts", "do not fit"});
}

TEST(FlightPlanIo, SafetyCheckNeedsAScene) {
  const FlightPlan plan =
      ParseFlightPlan(std::string(kOrbit) + "safety_distance_m: 0.5\n", "safe.yaml");
  ExpectInputError([&] { BuildTrajectory(plan, {}); },
                   {"safe.yaml:7", "safety_distance_m", "needs a scene"});
}

}  // namespace
}  // namespace ptisim::sim
