#pragma once
// A flight plan file (flightplans/*.yaml; docs/configuration.md lists every
// field) and its trajectory. LoadFlightPlan() reads and validates the file;
// BuildTrajectory() turns it into a Trajectory for one run (scene, distance
// query and seed), refusing plans that come closer to the geometry than the
// safety distance.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/flight/checkpoint.h"
#include "sim/flight/checkpoint_auto.h"
#include "sim/flight/circumvolant.h"
#include "sim/flight/handheld.h"
#include "sim/flight/perturbation.h"
#include "sim/flight/safety.h"
#include "sim/flight/trajectory.h"
#include "sim/scene/scene.h"
#include "slam/core/error.h"
#include "slam/core/yaml_reader.h"

namespace ptisim::sim {

// The checkpoint part of a plan file.
struct CheckpointPlanOptions {
  bool auto_generate = false;          // true: points from the scene (Figure 2)
  std::vector<Checkpoint> points;      // hand-written points (auto_generate false)
  AutoCheckpointOptions auto_options;  // used when auto_generate; safety filled at build
  TransitOptions transit;
};

// A parsed, range-checked plan file.
struct FlightPlan {
  std::string file;   // where it was read from
  std::string name;   // plan name (default: file stem)
  std::string type;   // "circumvolant", "checkpoint" or "handheld"
  std::string scene;  // scene file the plan was made for, resolved against the plan's
                      // folder ("" if none named)
  CameraTiming camera;
  // Minimum distance to any surface along the whole path, m. < 0: the type's
  // default (checkpoint: DefaultSafetyDistance(scene); others: no check);
  // 0: no check.
  double safety_distance_m = -1.0;
  double check_step_m = 0.05;  // path sampling of the safety check, m
  CircumvolantOptions circumvolant;
  CheckpointPlanOptions checkpoint;
  HandheldOptions handheld;
  PerturbationOptions perturbations;
  slam::InputLocation where;         // the file (messages)
  slam::InputLocation safety_where;  // the safety_distance_m field, or the file
};

// What a plan needs from the run.
struct FlightContext {
  const Scene* scene = nullptr;  // required by checkpoint plans and by safety checks
  DistanceQuery distance;        // e.g. wraps sim::Renderer::DistanceToGeometry
  uint64_t seed = 1;             // the run's seed: random bursts, jitter, tremor, gusts
};

// Reads a plan file; `overrides` are `--set plan.FIELD=VALUE` options.
// Throws slam::InputError naming file, line and field for anything malformed
// or out of range, and for unknown fields.
FlightPlan LoadFlightPlan(const std::string& path,
                          const std::vector<slam::YamlOverride>& overrides = {});
// Same from text (tests); `name` stands for the file in messages and is the
// folder `scene` is resolved against.
FlightPlan ParseFlightPlan(const std::string& text, const std::string& name,
                           const std::vector<slam::YamlOverride>& overrides = {});
// The fields the reader reads, as it declares them, for the generated
// reference (slam/core/field_docs.h), from built-in examples that reach every
// branch: with `type` "" the fields every plan has, with "circumvolant",
// "checkpoint" or "handheld" those only that type reads.
slam::FieldLog DescribeFlightPlan(const std::string& type);

// The safety distance BuildTrajectory() applies, m (0: none).
double ResolvedSafetyDistance(const FlightPlan& plan, const Scene* scene);

// Builds the trajectory. Throws slam::InputError when the plan is not
// feasible: a checkpoint or transit (named, with the time) or the path of
// any plan type (with the time) comes closer to the geometry than the safety
// distance, a burst does not fit in the plan, or a needed scene is missing.
Trajectory BuildTrajectory(const FlightPlan& plan, const FlightContext& context);

}  // namespace ptisim::sim
