#pragma once
// Safety distance checks of flight paths against the scene geometry
// (Section 2.1.1: the no-fly zone keeps a safety distance, typically 2.5 m).
// The distance query is a callback, so sim_flight does not link the
// renderer: pass sim::Renderer::DistanceToGeometry (Embree point query) or
// any other exact point-to-triangles distance.

#include <functional>
#include <optional>

#include <Eigen/Core>

#include "sim/flight/trajectory.h"
#include "sim/scene/scene.h"

namespace ptisim::sim {

// Distance (m) from a world point to the nearest surface, capped at
// max_distance_m (the value returned when nothing is nearer).
using DistanceQuery =
    std::function<double(const Eigen::Vector3d& point_enu, double max_distance_m)>;

// The nearest approach found on a stretch of path.
struct Clearance {
  double distance_m = 0.0;  // to the nearest surface, m
  double t_s = 0.0;         // when (or the fraction on a segment)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // where, world ENU, m
};

// Samples the trajectory on [t0_s, t1_s] so that consecutive samples are at
// most step_m apart (and 0.05 s), and returns the closest approach of the
// first stretch that comes nearer than safety_m, or nullopt when none does.
// The distance is 1-Lipschitz, so between samples the path can be at most
// step_m / 2 nearer than the samples show.
std::optional<Clearance> FindViolation(const Trajectory& trajectory,
                                       const DistanceQuery& distance, double safety_m,
                                       double step_m, double t0_s, double t1_s);

// The closest approach along the straight segment a -> b sampled every
// step_m (t_s is the fraction of the way, 0..1); distances capped at cap_m.
Clearance ClosestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const DistanceQuery& distance, double step_m, double cap_m);

// True for the classes of the inspected structure: tower (and stands),
// insulator and fitting.
bool IsInspectedStructure(ObjectClass c);

// Axis-aligned bounds of the inspected structure, world ENU.
struct StructureBounds {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  // m
  double height_m() const { return max.z(); }     // top above the origin, m
};
// Bounds of the tower, insulator and fitting meshes (conductors, ground and
// background excluded).
StructureBounds ComputeStructureBounds(const Scene& scene);

// The default safety distance of checkpoint plans for `scene`: the paper's
// 2.5 m for full-size towers, scaled by height / 10 m below 10 m (the 2.4 m
// miniature tower of Section 4.1 gets 0.6 m).
double DefaultSafetyDistance(const Scene& scene);

}  // namespace ptisim::sim
