// YAML reading of FlightPlan. Each reader call declares its field (key,
// default, range, meaning); docs/configuration.md is generated from them.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

#include "sim/flight/flight_plan.h"
#include "slam/core/check.h"
#include "slam/core/text_file.h"

namespace ptisim::sim {
namespace {

using slam::FieldDoc;
using slam::FieldLog;
using slam::YamlMap;

// Example plans that together reach every field, for DescribeFlightPlan:
// per type, one text per branch (speed_mps or duration_s, look_at or
// pitch_deg, ...); every one ends with kExampleCommon (`scene` and a burst
// are read only when given).
constexpr const char* kExampleCommon = R"(
scene: scene.yaml
perturbations:
  bursts: [{start_s: 10, yaw_rate_dps: 100}]
)";
const std::map<std::string, std::vector<const char*>> kExamplePlans = {
    {"circumvolant",
     {"type: circumvolant\ncentre: [0, 0]\ngimbal: {pitch_deg: 0}\n",
      "type: circumvolant\nspeed_mps: 1\ngimbal: {look_at: [0, 0, 1]}\n"}},
    {"checkpoint",
     {"type: checkpoint\npoints: [{name: a, position: [0, 0, 1], yaw_deg: 0}]\n",
      "type: checkpoint\npoints: [{name: a, position: [0, 0, 1], look_at: [1, 0, 1]}]\n",
      "type: checkpoint\nauto: true\n"}},
    {"handheld", {"type: handheld\ntremor: {}\n", "type: handheld\ncycles: 2\n"}},
};

// The location of `key` in `m` (or of `m` itself for ""), for errors raised
// after parsing. YamlMap only exposes locations through the errors it throws.
slam::InputLocation LocationOf(const YamlMap& m, const std::string& key) {
  try {
    m.Fail(key, "");
  } catch (const slam::InputError& e) {
    return e.where();
  }
  return {};  // not reached: Fail always throws
}

// Fails unless at most one of the keys is given; returns whether `a` is.
bool OneOf(const YamlMap& m, const std::string& a, const std::string& b) {
  if (m.Has(a) && m.Has(b)) m.Fail(b, "give either " + a + " or " + b + ", not both");
  return m.Has(a);
}

CameraTiming ReadCamera(const YamlMap& m) {
  CameraTiming c;
  c.rate_hz = m.Number("rate_hz", c.rate_hz, 0.1, 1000.0, "frames per second");
  c.exposure_s = m.Number("exposure_s", c.exposure_s, 0.0, 1.0,
                          "shutter time, shorter than 1 / rate_hz");
  if (c.exposure_s >= 1.0 / c.rate_hz)
    m.Fail("exposure_s", "must be shorter than the frame period 1 / rate_hz");
  m.Finish();
  return c;
}

JitterOptions ReadJitter(const YamlMap& m, JitterOptions j) {
  j.position_sigma_m = m.Number("position_sigma_m", j.position_sigma_m, 0.0, 5.0,
                                "RMS displacement per world axis");
  j.rotation_sigma_deg = m.Number("rotation_sigma_deg", j.rotation_sigma_deg, 0.0, 20.0,
                                  "RMS rotation about each camera axis");
  j.min_hz =
      m.Number("min_hz", j.min_hz, 0.001, 200.0, "lowest frequency of the sinusoids");
  j.max_hz = m.Number("max_hz", j.max_hz, 0.001, 200.0, "highest, at least min_hz");
  if (j.max_hz < j.min_hz) m.Fail("max_hz", "must be at least min_hz");
  j.terms = m.Int("terms", j.terms, 1, 64,
                  "sinusoids per axis, with seeded phases and frequencies");
  m.Finish();
  return j;
}

RotationBurst ReadBurst(const YamlMap& m) {
  RotationBurst b;
  b.where = LocationOf(m, "");
  b.start_s = m.Number("start_s", 0.0, 1e6, "when the burst starts");
  b.duration_s = m.Number("duration_s", b.duration_s, 0.01, 60.0,
                          "the camera swings away and back over this");
  b.yaw_rate_dps = m.Number("yaw_rate_dps", 0.0, -2000.0, 2000.0,
                            "peak rate about world +z, signed (this and/or pitch)");
  b.pitch_rate_dps = m.Number("pitch_rate_dps", 0.0, -2000.0, 2000.0,
                              "peak rate about the camera's x axis, signed");
  if (b.yaw_rate_dps == 0.0 && b.pitch_rate_dps == 0.0)
    m.Fail("yaw_rate_dps", "a burst needs yaw_rate_dps or pitch_rate_dps");
  m.Finish();
  return b;
}

PerturbationOptions ReadPerturbations(const YamlMap& m) {
  PerturbationOptions p;
  for (const YamlMap& b : m.MapList(
           "bursts", "rapid rotations at given times: A sin^4(pi s) over the burst"))
    p.bursts.push_back(ReadBurst(b));
  const YamlMap r =
      m.MapOrEmpty("random_bursts", "the same at seeded times, signs drawn at random");
  RandomBursts& rb = p.random_bursts;
  rb.where = LocationOf(m, m.Has("random_bursts") ? "random_bursts" : "");
  rb.count =
      r.Int("count", rb.count, 0, 1000, "bursts, one in each of count equal slots");
  rb.duration_s = r.Number("duration_s", rb.duration_s, 0.01, 60.0, "length of each");
  rb.yaw_rate_dps =
      r.Number("yaw_rate_dps", rb.yaw_rate_dps, 0.0, 2000.0, "peak yaw rate of each");
  rb.pitch_rate_dps = r.Number("pitch_rate_dps", rb.pitch_rate_dps, 0.0, 2000.0,
                               "peak pitch rate of each");
  rb.margin_s = r.Number("margin_s", rb.margin_s, 0.0, 1e6,
                         "no burst closer than this to the start or the end");
  r.Finish();
  p.jitter = ReadJitter(
      m.MapOrEmpty("jitter", "smooth noise: sums of sinusoids on position and rotation"),
      p.jitter);
  const YamlMap w = m.MapOrEmpty("wind", "drift and gusts that displace the camera");
  p.wind.drift_mps =
      w.Vector3("drift_mps", p.wind.drift_mps, "steady drift velocity, world");
  if (p.wind.drift_mps.norm() > 5.0) w.Fail("drift_mps", "drift faster than 5 m/s");
  p.wind.ramp_s = w.Number("ramp_s", p.wind.ramp_s, 0.0, 1e4,
                           "the drift builds up from rest over this");
  p.wind.gust_m = w.Number("gust_m", p.wind.gust_m, 0.0, 10.0,
                           "RMS gust displacement per horizontal axis");
  p.wind.gust_period_s =
      w.Number("gust_period_s", p.wind.gust_period_s, 0.1, 1e4, "typical gust period");
  w.Finish();
  m.Finish();
  return p;
}

void ReadCircumvolant(const YamlMap& m, CircumvolantOptions* o) {
  if (m.Has("centre")) {
    const std::string fallback = slam::NumbersText({o->centre.x(), o->centre.y()});
    const std::vector<double> c =
        m.Numbers("centre", {"orbit centre [x, y]", fallback.c_str()});
    if (c.size() != 2) m.Fail("centre", "expected two numbers [x, y]");
    o->centre = Eigen::Vector2d(c[0], c[1]);
  }
  o->radius_m = m.Number("radius_m", o->radius_m, 0.1, 1000.0, "orbit radius");
  o->altitude_m =
      m.Number("altitude_m", o->altitude_m, -100.0, 1000.0, "height at the start");
  o->altitude_end_m =
      m.Number("altitude_end_m", o->altitude_m, -100.0, 1000.0,
               {"height at the end, linear in progress (a helix)", "altitude_m"});
  o->altitude_amplitude_m = m.Number("altitude_amplitude_m", o->altitude_amplitude_m, 0.0,
                                     100.0, "sinusoidal height swing added on top");
  o->altitude_cycles_per_lap =
      m.Number("altitude_cycles_per_lap", o->altitude_cycles_per_lap, 0.0, 100.0,
               "periods of that swing per lap");
  o->laps = m.Number("laps", o->laps, 0.01, 100.0,
                     "turns around the centre (fractions allowed)");
  if (OneOf(m, "speed_mps", "duration_s")) {
    // Read only when given: the fallback is never taken.
    o->speed_mps = m.Number("speed_mps", 0.0, 0.01, 50.0,
                            {"cruise speed; give this or duration_s", ""});
  } else {
    o->speed_mps = 0.0;
    o->duration_s =
        m.Number("duration_s", o->duration_s, 0.1, 1e5,
                 "whole flight; cruise speed = length / (duration_s - ramp_s)");
  }
  o->ramp_s = m.Number("ramp_s", o->ramp_s, 0.0, 1e4,
                       "start and stop ramp each, minimum jerk; 0: constant speed");
  o->clockwise = m.Choice("direction", "ccw", {"ccw", "cw"},
                          "the sense of the orbit, seen from above") == "cw";
  o->start_angle_deg =
      m.Number("start_angle_deg", o->start_angle_deg, -360.0, 360.0,
               "start about the centre, from east counter-clockwise (-90: south)");
  const YamlMap g = m.MapOrEmpty("gimbal", "the camera's aim: look_at or pitch_deg");
  OneOf(g, "look_at", "pitch_deg");  // refuses both
  o->gimbal_look_at = !g.Has("pitch_deg");
  if (o->gimbal_look_at) {
    o->look_at =
        g.Vector3("look_at", o->look_at, "keep this point on the optical axis, world");
    const double off = (o->look_at.head<2>() - o->centre).norm();
    if (std::abs(off - o->radius_m) < 0.05)
      g.Fail("look_at", "lies on the orbit (the camera would pass over it)");
  } else {
    // Read only when given: the fallback is never taken.
    o->pitch_deg = g.Number("pitch_deg", 0.0, -90.0, 90.0,
                            {"instead: face the centre level and hold this pitch", ""});
  }
  g.Finish();
  if (!o->Check()) m.Fail("ramp_s", "the start and stop ramps must fit in the flight");
}

Checkpoint ReadPoint(const YamlMap& m, double hover_s) {
  Checkpoint p;
  p.where = LocationOf(m, "");
  p.name =
      m.String("name", FieldDoc("named in messages, e.g. when the point is too close"));
  p.position = m.Vector3("position", "where the camera hovers, world");
  if (OneOf(m, "look_at", "yaw_deg")) {
    // Read only when given: the fallback is never taken.
    const Eigen::Vector3d look =
        m.Vector3("look_at", Eigen::Vector3d::Zero(),
                  {"aim at this point instead of yaw_deg and pitch_deg", ""});
    const Eigen::Vector3d d = look - p.position;
    if (d.head<2>().norm() < 1e-3) m.Fail("look_at", "straight above or below the point");
    p.yaw_deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    p.pitch_deg = std::atan2(d.z(), d.head<2>().norm()) * 180.0 / M_PI;
    p.look_at = look;
    if (m.Has("pitch_deg")) m.Fail("pitch_deg", "give either look_at or yaw/pitch");
  } else {
    p.yaw_deg = m.Number("yaw_deg", -360.0, 360.0,
                         "heading, from east counter-clockwise; required unless look_at");
    p.pitch_deg =
        m.Number("pitch_deg", 0.0, -90.0, 90.0, "gimbal pitch, positive looks up");
  }
  p.hover_s =
      m.Number("hover_s", hover_s, 0.0, 1e4,
               {"time still at the point; 0: a pass point", "the plan's hover_s"});
  m.Finish();
  return p;
}

void ReadAuto(const YamlMap& m, AutoCheckpointOptions* o) {
  o->where = LocationOf(m, "auto");
  o->standoff_m = m.Number("standoff_m", 0.0, 0.0, 1000.0,
                           {"first distance tried from each target", "1.6 x safety"});
  o->overview_distance_m = m.Number("overview_distance_m", 0.0, 0.0, 10000.0,
                                    {"distance of the overview", "1.1 x tower height"});
  o->view_azimuth_deg = m.Number("view_azimuth_deg", o->view_azimuth_deg, -90.0, 90.0,
                                 "outward views turned this far towards the front");
  o->margin = m.Number("margin", o->margin, 0.0, 2.0,
                       "hover points keep (1 + margin) x safety from the geometry");
  const YamlMap t =
      m.MapOrEmpty("targets", "the target groups of the tour, in its order");
  // The groups in tour order, each with what it adds to the tour.
  const std::vector<std::pair<const char*, const char*>> groups = {
      {"overview", "the whole tower from the front"},
      {"top", "the tower top and the strings below the peak"},
      {"insulators", "every insulator string"},
      {"fittings", "the lowest strings' clamps and the dampers next to them"},
      {"body", "the tower body"},
      {"line", "the line corridor, from above the top"}};
  std::vector<std::string> include;
  for (const auto& [g, meaning] : groups) {
    if (t.Bool(g, true, meaning)) include.push_back(g);
  }
  if (include.empty()) m.Fail("targets", "all target groups are switched off");
  t.Finish();
  o->include = include;
}

void ReadCheckpoint(const YamlMap& m, CheckpointPlanOptions* o) {
  TransitOptions& t = o->transit;
  t.speed_mps = m.Number("speed_mps", t.speed_mps, 0.01, 50.0,
                         "peak transit speed; a transit of D m lasts >= 1.875 D / speed");
  t.yaw_rate_dps = m.Number("yaw_rate_dps", t.yaw_rate_dps, 0.1, 1000.0,
                            "peak yaw and pitch rate of a transit");
  t.min_transit_s =
      m.Number("min_transit_s", t.min_transit_s, 0.01, 1e4, "shortest transit");
  const double hover_s = m.Number("hover_s", 3.0, 0.0, 1e4, "hover time of every point");
  o->auto_generate =
      m.Bool("auto", false, "true: generate the points from the scene (Figure 2's tour)");
  if (o->auto_generate) {
    if (m.Has("points")) m.Fail("points", "give either auto: true or points, not both");
    ReadAuto(m, &o->auto_options);
    o->auto_options.hover_s = hover_s;
    return;
  }
  for (const YamlMap& p : m.MapList("points", "hand-written points, in flight order"))
    o->points.push_back(ReadPoint(p, hover_s));
  if (o->points.empty()) m.Fail("points", "a checkpoint plan needs points or auto: true");
  double total = 0.0;
  for (const Checkpoint& p : o->points) total += p.hover_s;
  if (o->points.size() == 1 && total <= 0.0)
    m.Fail("points", "a single point needs hover_s > 0");
}

void ReadHandheld(const YamlMap& m, HandheldOptions* o, JitterOptions* tremor) {
  o->target = m.Vector3("target", o->target, "the point faced, world");
  o->look_direction_deg = m.Number(
      "look_direction_deg", o->look_direction_deg, -360.0, 360.0,
      "mean viewing direction as a yaw (0: looking east, from west of the target)");
  o->distance_m = m.Number("distance_m", o->distance_m, 0.1, 1000.0,
                           "horizontal distance from the target to the sweep's centre");
  o->height_m = m.Number("height_m", o->height_m, -100.0, 1000.0, "camera height");
  o->amplitude_m = m.Number("amplitude_m", o->amplitude_m, 0.0, 100.0,
                            "half-width of the sweep, across the viewing direction");
  o->period_s =
      m.Number("period_s", o->period_s, 0.1, 1e4, "one full sweep left-right-left");
  if (OneOf(m, "cycles", "duration_s")) {
    // Read only when given: the fallback is never taken.
    o->duration_s = m.Number("cycles", 0.0, 0.01, 1e4,
                             {"number of sweeps; give this or duration_s", ""}) *
                    o->period_s;
  } else {
    o->duration_s = m.Number("duration_s", o->duration_s, 0.1, 1e5, "whole recording");
  }
  o->ramp_s = m.Number("ramp_s", o->ramp_s, 0.0, 1e4,
                       "the sweep fades in and out over this, each");
  o->phase_deg =
      m.Number("phase_deg", o->phase_deg, -360.0, 360.0,
               "sweep phase at t = 0 (0: centre, moving to the camera's left)");
  o->look_at_target =
      m.Choice("look", "target", {"target", "fixed"},
               "target: keep the target centred; fixed: hold the mean direction") ==
      "target";
  const YamlMap t =
      m.MapOrEmpty("tremor", "hand tremor: smooth noise as perturbations.jitter");
  JitterOptions defaults;  // physiological tremor: ~1 mm, ~0.1 deg, 4-12 Hz
  defaults.position_sigma_m = 0.001;
  defaults.rotation_sigma_deg = 0.1;
  defaults.min_hz = 4.0;
  defaults.max_hz = 12.0;
  const bool enabled =
      t.Bool("enabled", m.Has("tremor"), {"add the tremor", "true when tremor is given"});
  const JitterOptions read = ReadJitter(t, defaults);
  if (enabled) *tremor = read;
  if (!o->Check()) m.Fail("ramp_s", "the fade-in and fade-out must fit in the recording");
}

FlightPlan ReadFlightPlan(const YamlMap& root) {
  const std::string& name = root.file();
  FlightPlan plan;
  plan.file = name;
  plan.where = LocationOf(root, "");
  if (!root.Has("type"))
    root.Fail("type", "required field is missing (circumvolant, checkpoint or handheld)");
  plan.type = root.Choice("type", "", {"circumvolant", "checkpoint", "handheld"},
                          "how the camera moves; each type has its fields below");
  plan.name = root.String("name", std::filesystem::path(name).stem().string(),
                          {"plan name used in outputs", "file name"});
  if (root.Has("scene")) {
    const std::filesystem::path dir = std::filesystem::path(name).parent_path();
    // Read only when given: the fallback is never taken.
    plan.scene = (dir / root.String("scene", "",
                                    {"the scene the plan was made for, relative to the "
                                     "plan file",
                                     ""}))
                     .lexically_normal()
                     .string();
  }
  plan.camera = ReadCamera(root.MapOrEmpty("camera", "frame timing"));
  plan.safety_where =
      LocationOf(root, root.Has("safety_distance_m") ? "safety_distance_m" : "");
  plan.safety_distance_m = root.Number(
      "safety_distance_m", -1.0, -1.0, 1000.0,
      {"the whole flown path keeps this from every surface (needs the scene); "
       "0: no check; checkpoint plans of towers under 10 m: 2.5 x height / 10 m",
       "checkpoint: 2.5; others: 0"});
  plan.check_step_m = root.Number("check_step_m", plan.check_step_m, 0.001, 10.0,
                                  "path sampling of the safety check");
  if (plan.type == "circumvolant") ReadCircumvolant(root, &plan.circumvolant);
  if (plan.type == "checkpoint") ReadCheckpoint(root, &plan.checkpoint);
  if (plan.type == "handheld")
    ReadHandheld(root, &plan.handheld, &plan.perturbations.tremor);
  const JitterOptions tremor = plan.perturbations.tremor;
  plan.perturbations = ReadPerturbations(
      root.MapOrEmpty("perturbations", "added to any plan: bursts, jitter, wind"));
  plan.perturbations.tremor = tremor;
  root.Finish();
  return plan;
}

// The merged log of the example plans of `type`.
FieldLog DescribeType(const std::string& type) {
  std::vector<FieldLog> logs;
  for (const char* text : kExamplePlans.at(type)) {
    auto log = std::make_shared<FieldLog>();
    ReadFlightPlan(YamlMap::Describe(std::string(text) + kExampleCommon,
                                     "<example " + type + " plan>", log));
    logs.push_back(*log);
  }
  return slam::MergeFieldLogs(logs);
}

}  // namespace

FlightPlan ParseFlightPlan(const std::string& text, const std::string& name,
                           const std::vector<slam::YamlOverride>& overrides) {
  return ReadFlightPlan(YamlMap::Parse(text, name, overrides, "plan."));
}

FlightPlan LoadFlightPlan(const std::string& path,
                          const std::vector<slam::YamlOverride>& overrides) {
  // ReadTextFile refuses FIFOs (open() would block) and folders.
  return ParseFlightPlan(slam::ReadTextFile(path), path, overrides);
}

FieldLog DescribeFlightPlan(const std::string& type) {
  PTISIM_CHECK(type.empty() || kExamplePlans.count(type) == 1) << "no plan type " << type;
  std::map<std::string, FieldLog> logs;
  for (const auto& [t, texts] : kExamplePlans) logs[t] = DescribeType(t);
  const auto in_every_type = [&](const std::string& path) {
    for (const auto& [t, log] : logs) {
      if (std::none_of(log.begin(), log.end(),
                       [&](const slam::FieldRecord& r) { return r.path == path; }))
        return false;
    }
    return true;
  };
  FieldLog out;
  for (const slam::FieldRecord& r : logs.at(type.empty() ? "circumvolant" : type)) {
    if (in_every_type(r.path) == type.empty()) out.push_back(r);
  }
  return out;
}

}  // namespace ptisim::sim
