#pragma once
// Automatic checkpoint plans from a scene's components, after Figure 2:
// an overview of the tower (A), the tower top, each insulator string (F-H,
// K-M), a clamp and a damper on each side (I, J), the tower body, and a view
// down the line corridor (N). Every hover point keeps the safety distance
// from ALL geometry (checked with the distance query), and transits that
// would pass too close are re-routed through via points.

#include <string>
#include <vector>

#include "sim/flight/safety.h"
#include "sim/flight/trajectory.h"
#include "sim/scene/scene.h"
#include "slam/core/error.h"

namespace ptisim::sim {

// Options of the automatic checkpoint generator (`auto: true`).
struct AutoCheckpointOptions {
  double safety_distance_m = 2.5;  // minimum distance to any surface, m
  double standoff_m =
      0.0;  // first-choice distance from each target, m; <= 0: 1.6 x safety
  double overview_distance_m =
      0.0;  // distance of the overview, m; <= 0: 1.1 x tower height
  // Outward views of strings and fittings are turned this far towards the
  // front of the tower (-y, across the line), degrees.
  double view_azimuth_deg = 30.0;
  double hover_s = 3.0;  // hover time at each point, s
  double margin = 0.2;   // hover points keep (1 + margin) x safety, fraction
  double step_m = 0.05;  // path sampling for the checks, m
  // Target groups, in tour order: overview, top, insulators, fittings, body,
  // line (any subset).
  std::vector<std::string> include = {"overview", "top",  "insulators",
                                      "fittings", "body", "line"};
  slam::InputLocation where;  // the plan's `auto` field, for messages
  bool Check() const;         // ranges and names valid
};

// The hover points for `scene`, named "<letter>_<target>" in tour order
// (A, B, ...), without via points. Throws slam::InputError (at
// options.where) when a target has no safe hover point.
std::vector<Checkpoint> GenerateCheckpoints(const Scene& scene,
                                            const DistanceQuery& distance,
                                            const AutoCheckpointOptions& options);

// Inserts via points (hover 0 s) wherever the straight transit between two
// consecutive points passes within safety x (1 + margin / 2) of the geometry,
// pushing the path outward from the tower axis and upward. Throws
// slam::InputError naming the transit when no detour is found.
std::vector<Checkpoint> RouteAroundGeometry(const std::vector<Checkpoint>& points,
                                            const Scene& scene,
                                            const DistanceQuery& distance,
                                            const AutoCheckpointOptions& options);

}  // namespace ptisim::sim
