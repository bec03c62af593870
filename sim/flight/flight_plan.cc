#include "sim/flight/flight_plan.h"

#include <memory>

#include "sim/flight/messages.h"

namespace ptisim::sim {
namespace {

using flight_internal::Num;
using flight_internal::Vec;

// Names the part of a checkpoint flight that t_s falls in, and where the
// plan file defines it.
std::string PartAt(const std::vector<Checkpoint>& points, double t_s,
                   slam::InputLocation* where) {
  for (size_t i = 0; i < points.size(); ++i) {
    const Checkpoint& p = points[i];
    if (t_s <= p.leave_s + 1e-9) {
      *where = p.where;
      if (t_s >= p.arrive_s - 1e-9) {
        return std::string(p.via ? "via point '" : "checkpoint '") + p.name + "'";
      }
      return "transit from '" + points[i - 1].name + "' to '" + p.name + "'";
    }
  }
  *where = points.back().where;
  return "checkpoint '" + points.back().name + "'";
}

void CheckWholePath(const Trajectory& trajectory, const FlightPlan& plan,
                    const FlightContext& context, double safety) {
  const std::optional<Clearance> v =
      FindViolation(trajectory, context.distance, safety, plan.check_step_m, 0.0,
                    trajectory.duration_s());
  if (!v) return;
  slam::InputLocation where = plan.safety_where;
  std::string part = "the " + plan.type + " path";
  if (!trajectory.checkpoints().empty())
    part = PartAt(trajectory.checkpoints(), v->t_s, &where);
  throw slam::InputError(
      where, part + " passes " + Num(v->distance_m) + " m from the geometry at t = " +
                 Num(v->t_s) + " s, position " + Vec(v->position) +
                 ", closer than the safety distance " + Num(safety) + " m");
}

std::vector<Checkpoint> CheckpointsFor(const FlightPlan& plan,
                                       const FlightContext& context, double safety) {
  const CheckpointPlanOptions& c = plan.checkpoint;
  if (!c.auto_generate) {
    if (safety <= 0.0) return c.points;
    // Each hover point first, so the message names the point itself.
    for (const Checkpoint& p : c.points) {
      const double d = context.distance(p.position, 2.0 * safety);
      if (d < safety) {
        throw slam::InputError(p.where, "checkpoint '" + p.name + "' at " +
                                            Vec(p.position) + " is " + Num(d) +
                                            " m from the geometry, closer than the "
                                            "safety distance " +
                                            Num(safety) + " m");
      }
    }
    return c.points;
  }
  AutoCheckpointOptions o = c.auto_options;
  o.safety_distance_m = safety;
  o.step_m = plan.check_step_m;
  const std::vector<Checkpoint> points =
      GenerateCheckpoints(*context.scene, context.distance, o);
  return RouteAroundGeometry(points, *context.scene, context.distance, o);
}

}  // namespace

double ResolvedSafetyDistance(const FlightPlan& plan, const Scene* scene) {
  if (plan.safety_distance_m >= 0.0) return plan.safety_distance_m;
  if (plan.type != "checkpoint") return 0.0;
  return scene ? DefaultSafetyDistance(*scene) : 2.5;
}

Trajectory BuildTrajectory(const FlightPlan& plan, const FlightContext& context) {
  const double safety = ResolvedSafetyDistance(plan, context.scene);
  const bool needs_scene =
      safety > 0.0 || (plan.type == "checkpoint" && plan.checkpoint.auto_generate);
  if (needs_scene && (context.scene == nullptr || !context.distance)) {
    throw slam::InputError(plan.safety_where,
                           "this " + plan.type +
                               " plan needs a scene and its distance query (safety "
                               "distance " +
                               Num(safety) + " m" +
                               (plan.checkpoint.auto_generate ? ", auto points" : "") +
                               ")");
  }
  std::shared_ptr<const PlannedMotion> motion;
  std::vector<Checkpoint> checkpoints;
  if (plan.type == "circumvolant") {
    motion = std::make_shared<CircumvolantMotion>(plan.circumvolant);
  } else if (plan.type == "handheld") {
    motion = std::make_shared<HandheldMotion>(plan.handheld);
  } else {
    auto m = std::make_shared<CheckpointMotion>(CheckpointsFor(plan, context, safety),
                                                plan.checkpoint.transit);
    checkpoints = m->points();
    motion = m;
  }
  Perturbations perturbations(plan.perturbations, context.seed, motion->duration_s());
  Trajectory trajectory(plan.type, motion, std::move(perturbations), plan.camera,
                        std::move(checkpoints));
  if (safety > 0.0) CheckWholePath(trajectory, plan, context, safety);
  return trajectory;
}

}  // namespace ptisim::sim
