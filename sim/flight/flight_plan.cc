#include "sim/flight/flight_plan.h"

#include <algorithm>
#include <cmath>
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

// Distance queries of one safety check at most (1.26 million took 0.5 s on
// the miniature tower, measured here). A plan asking for more (a long path
// at a fine check_step_m) is refused before the check runs, instead of
// checking for minutes without a word.
constexpr double kMaxSafetySamples = 5e6;

// The samples FindViolation will take: the path length over the step, or
// the duration over its 0.05 s cap, whichever is more. The length is summed
// over 10,000 coarse samples, which the true length exceeds but little.
double SafetySamples(const Trajectory& trajectory, double step_m) {
  constexpr int kCoarse = 10000;
  const double duration = trajectory.duration_s();
  double length_m = 0.0;
  Eigen::Vector3d last = trajectory.Evaluate(0.0).world_from_cam.translation;
  for (int i = 1; i <= kCoarse; ++i) {
    const Eigen::Vector3d p =
        trajectory.Evaluate(duration * i / kCoarse).world_from_cam.translation;
    length_m += (p - last).norm();
    last = p;
  }
  return std::max(length_m / step_m, duration / 0.05);
}

void CheckWholePath(const Trajectory& trajectory, const FlightPlan& plan,
                    const FlightContext& context, double safety) {
  const double samples = SafetySamples(trajectory, plan.check_step_m);
  if (samples > kMaxSafetySamples) {
    throw slam::InputError(
        plan.safety_where,
        "the safety check of this " + Num(trajectory.duration_s()) +
            " s path would take " + std::to_string(std::llround(samples)) +
            " distance queries at check_step_m " + Num(plan.check_step_m) +
            " m; at most " + std::to_string(std::llround(kMaxSafetySamples)) +
            ": raise check_step_m or shorten the plan");
  }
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
