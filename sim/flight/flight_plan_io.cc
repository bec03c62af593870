// YAML reading of FlightPlan; every field is documented in
// flightplans/README.md.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/flight/flight_plan.h"
#include "slam/core/text_file.h"

namespace ptisim::sim {
namespace {

using slam::YamlMap;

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
  c.rate_hz = m.Number("rate_hz", c.rate_hz, 0.1, 1000.0);
  c.exposure_s = m.Number("exposure_s", c.exposure_s, 0.0, 1.0);
  if (c.exposure_s >= 1.0 / c.rate_hz)
    m.Fail("exposure_s", "must be shorter than the frame period 1 / rate_hz");
  m.Finish();
  return c;
}

JitterOptions ReadJitter(const YamlMap& m, JitterOptions j) {
  j.position_sigma_m = m.Number("position_sigma_m", j.position_sigma_m, 0.0, 5.0);
  j.rotation_sigma_deg = m.Number("rotation_sigma_deg", j.rotation_sigma_deg, 0.0, 20.0);
  j.min_hz = m.Number("min_hz", j.min_hz, 0.001, 200.0);
  j.max_hz = m.Number("max_hz", j.max_hz, 0.001, 200.0);
  if (j.max_hz < j.min_hz) m.Fail("max_hz", "must be at least min_hz");
  j.terms = m.Int("terms", j.terms, 1, 64);
  m.Finish();
  return j;
}

RotationBurst ReadBurst(const YamlMap& m) {
  RotationBurst b;
  b.where = LocationOf(m, "");
  b.start_s = m.Number("start_s", 0.0, 1e6);
  b.duration_s = m.Number("duration_s", b.duration_s, 0.01, 60.0);
  b.yaw_rate_dps = m.Number("yaw_rate_dps", 0.0, -2000.0, 2000.0);
  b.pitch_rate_dps = m.Number("pitch_rate_dps", 0.0, -2000.0, 2000.0);
  if (b.yaw_rate_dps == 0.0 && b.pitch_rate_dps == 0.0)
    m.Fail("yaw_rate_dps", "a burst needs yaw_rate_dps or pitch_rate_dps");
  m.Finish();
  return b;
}

PerturbationOptions ReadPerturbations(const YamlMap& m) {
  PerturbationOptions p;
  for (const YamlMap& b : m.MapList("bursts")) p.bursts.push_back(ReadBurst(b));
  const YamlMap r = m.MapOrEmpty("random_bursts");
  RandomBursts& rb = p.random_bursts;
  rb.where = LocationOf(m, m.Has("random_bursts") ? "random_bursts" : "");
  rb.count = r.Int("count", rb.count, 0, 1000);
  rb.duration_s = r.Number("duration_s", rb.duration_s, 0.01, 60.0);
  rb.yaw_rate_dps = r.Number("yaw_rate_dps", rb.yaw_rate_dps, 0.0, 2000.0);
  rb.pitch_rate_dps = r.Number("pitch_rate_dps", rb.pitch_rate_dps, 0.0, 2000.0);
  rb.margin_s = r.Number("margin_s", rb.margin_s, 0.0, 1e6);
  r.Finish();
  p.jitter = ReadJitter(m.MapOrEmpty("jitter"), p.jitter);
  const YamlMap w = m.MapOrEmpty("wind");
  p.wind.drift_mps = w.Vector3("drift_mps", p.wind.drift_mps);
  if (p.wind.drift_mps.norm() > 5.0) w.Fail("drift_mps", "drift faster than 5 m/s");
  p.wind.ramp_s = w.Number("ramp_s", p.wind.ramp_s, 0.0, 1e4);
  p.wind.gust_m = w.Number("gust_m", p.wind.gust_m, 0.0, 10.0);
  p.wind.gust_period_s = w.Number("gust_period_s", p.wind.gust_period_s, 0.1, 1e4);
  w.Finish();
  m.Finish();
  return p;
}

void ReadCircumvolant(const YamlMap& m, CircumvolantOptions* o) {
  if (m.Has("centre")) {
    const std::vector<double> c = m.Numbers("centre");
    if (c.size() != 2) m.Fail("centre", "expected two numbers [x, y]");
    o->centre = Eigen::Vector2d(c[0], c[1]);
  }
  o->radius_m = m.Number("radius_m", o->radius_m, 0.1, 1000.0);
  o->altitude_m = m.Number("altitude_m", o->altitude_m, -100.0, 1000.0);
  o->altitude_end_m = m.Number("altitude_end_m", o->altitude_m, -100.0, 1000.0);
  o->altitude_amplitude_m =
      m.Number("altitude_amplitude_m", o->altitude_amplitude_m, 0.0, 100.0);
  o->altitude_cycles_per_lap =
      m.Number("altitude_cycles_per_lap", o->altitude_cycles_per_lap, 0.0, 100.0);
  o->laps = m.Number("laps", o->laps, 0.01, 100.0);
  if (OneOf(m, "speed_mps", "duration_s")) {
    o->speed_mps = m.Number("speed_mps", 0.01, 50.0);
  } else {
    o->speed_mps = 0.0;
    o->duration_s = m.Number("duration_s", o->duration_s, 0.1, 1e5);
  }
  o->ramp_s = m.Number("ramp_s", o->ramp_s, 0.0, 1e4);
  o->clockwise = m.Choice("direction", "ccw", {"ccw", "cw"}) == "cw";
  o->start_angle_deg = m.Number("start_angle_deg", o->start_angle_deg, -360.0, 360.0);
  const YamlMap g = m.MapOrEmpty("gimbal");
  OneOf(g, "look_at", "pitch_deg");  // refuses both
  o->gimbal_look_at = !g.Has("pitch_deg");
  if (o->gimbal_look_at) {
    o->look_at = g.Vector3("look_at", o->look_at);
    const double off = (o->look_at.head<2>() - o->centre).norm();
    if (std::abs(off - o->radius_m) < 0.05)
      g.Fail("look_at", "lies on the orbit (the camera would pass over it)");
  } else {
    o->pitch_deg = g.Number("pitch_deg", -90.0, 90.0);
  }
  g.Finish();
  if (!o->Check()) m.Fail("ramp_s", "the start and stop ramps must fit in the flight");
}

Checkpoint ReadPoint(const YamlMap& m, double hover_s) {
  Checkpoint p;
  p.where = LocationOf(m, "");
  p.name = m.String("name");
  p.position = m.Vector3("position");
  if (OneOf(m, "look_at", "yaw_deg")) {
    const Eigen::Vector3d look = m.Vector3("look_at");
    const Eigen::Vector3d d = look - p.position;
    if (d.head<2>().norm() < 1e-3) m.Fail("look_at", "straight above or below the point");
    p.yaw_deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    p.pitch_deg = std::atan2(d.z(), d.head<2>().norm()) * 180.0 / M_PI;
    p.look_at = look;
    if (m.Has("pitch_deg")) m.Fail("pitch_deg", "give either look_at or yaw/pitch");
  } else {
    p.yaw_deg = m.Number("yaw_deg", -360.0, 360.0);
    p.pitch_deg = m.Number("pitch_deg", 0.0, -90.0, 90.0);
  }
  p.hover_s = m.Number("hover_s", hover_s, 0.0, 1e4);
  m.Finish();
  return p;
}

void ReadAuto(const YamlMap& m, AutoCheckpointOptions* o) {
  o->where = LocationOf(m, "auto");
  o->standoff_m = m.Number("standoff_m", 0.0, 0.0, 1000.0);
  o->overview_distance_m = m.Number("overview_distance_m", 0.0, 0.0, 10000.0);
  o->view_azimuth_deg = m.Number("view_azimuth_deg", o->view_azimuth_deg, -90.0, 90.0);
  o->margin = m.Number("margin", o->margin, 0.0, 2.0);
  const YamlMap t = m.MapOrEmpty("targets");
  std::vector<std::string> include;
  for (const char* g : {"overview", "top", "insulators", "fittings", "body", "line"}) {
    if (t.Bool(g, true)) include.push_back(g);
  }
  if (include.empty()) m.Fail("targets", "all target groups are switched off");
  t.Finish();
  o->include = include;
}

void ReadCheckpoint(const YamlMap& m, CheckpointPlanOptions* o) {
  TransitOptions& t = o->transit;
  t.speed_mps = m.Number("speed_mps", t.speed_mps, 0.01, 50.0);
  t.yaw_rate_dps = m.Number("yaw_rate_dps", t.yaw_rate_dps, 0.1, 1000.0);
  t.min_transit_s = m.Number("min_transit_s", t.min_transit_s, 0.01, 1e4);
  const double hover_s = m.Number("hover_s", 3.0, 0.0, 1e4);
  o->auto_generate = m.Bool("auto", false);
  if (o->auto_generate) {
    if (m.Has("points")) m.Fail("points", "give either auto: true or points, not both");
    ReadAuto(m, &o->auto_options);
    o->auto_options.hover_s = hover_s;
    return;
  }
  for (const YamlMap& p : m.MapList("points")) o->points.push_back(ReadPoint(p, hover_s));
  if (o->points.empty()) m.Fail("points", "a checkpoint plan needs points or auto: true");
  double total = 0.0;
  for (const Checkpoint& p : o->points) total += p.hover_s;
  if (o->points.size() == 1 && total <= 0.0)
    m.Fail("points", "a single point needs hover_s > 0");
}

void ReadHandheld(const YamlMap& m, HandheldOptions* o, JitterOptions* tremor) {
  o->target = m.Vector3("target", o->target);
  o->look_direction_deg =
      m.Number("look_direction_deg", o->look_direction_deg, -360.0, 360.0);
  o->distance_m = m.Number("distance_m", o->distance_m, 0.1, 1000.0);
  o->height_m = m.Number("height_m", o->height_m, -100.0, 1000.0);
  o->amplitude_m = m.Number("amplitude_m", o->amplitude_m, 0.0, 100.0);
  o->period_s = m.Number("period_s", o->period_s, 0.1, 1e4);
  if (OneOf(m, "cycles", "duration_s")) {
    o->duration_s = m.Number("cycles", 0.01, 1e4) * o->period_s;
  } else {
    o->duration_s = m.Number("duration_s", o->duration_s, 0.1, 1e5);
  }
  o->ramp_s = m.Number("ramp_s", o->ramp_s, 0.0, 1e4);
  o->phase_deg = m.Number("phase_deg", o->phase_deg, -360.0, 360.0);
  o->look_at_target = m.Choice("look", "target", {"target", "fixed"}) == "target";
  const YamlMap t = m.MapOrEmpty("tremor");
  JitterOptions defaults;  // physiological tremor: ~1 mm, ~0.1 deg, 4-12 Hz
  defaults.position_sigma_m = 0.001;
  defaults.rotation_sigma_deg = 0.1;
  defaults.min_hz = 4.0;
  defaults.max_hz = 12.0;
  const bool enabled = t.Bool("enabled", m.Has("tremor"));
  const JitterOptions read = ReadJitter(t, defaults);
  if (enabled) *tremor = read;
  if (!o->Check()) m.Fail("ramp_s", "the fade-in and fade-out must fit in the recording");
}

}  // namespace

FlightPlan ParseFlightPlan(const std::string& text, const std::string& name,
                           const std::vector<slam::YamlOverride>& overrides) {
  const YamlMap root = YamlMap::Parse(text, name, overrides, "plan.");
  FlightPlan plan;
  plan.file = name;
  plan.where = LocationOf(root, "");
  if (!root.Has("type"))
    root.Fail("type", "required field is missing (circumvolant, checkpoint or handheld)");
  plan.type = root.Choice("type", "", {"circumvolant", "checkpoint", "handheld"});
  plan.name = root.String("name", std::filesystem::path(name).stem().string());
  if (root.Has("scene")) {
    const std::filesystem::path dir = std::filesystem::path(name).parent_path();
    plan.scene = (dir / root.String("scene")).lexically_normal().string();
  }
  plan.camera = ReadCamera(root.MapOrEmpty("camera"));
  plan.safety_where =
      LocationOf(root, root.Has("safety_distance_m") ? "safety_distance_m" : "");
  plan.safety_distance_m = root.Number("safety_distance_m", -1.0, -1.0, 1000.0);
  plan.check_step_m = root.Number("check_step_m", plan.check_step_m, 0.001, 10.0);
  if (plan.type == "circumvolant") ReadCircumvolant(root, &plan.circumvolant);
  if (plan.type == "checkpoint") ReadCheckpoint(root, &plan.checkpoint);
  if (plan.type == "handheld")
    ReadHandheld(root, &plan.handheld, &plan.perturbations.tremor);
  const JitterOptions tremor = plan.perturbations.tremor;
  plan.perturbations = ReadPerturbations(root.MapOrEmpty("perturbations"));
  plan.perturbations.tremor = tremor;
  root.Finish();
  return plan;
}

FlightPlan LoadFlightPlan(const std::string& path,
                          const std::vector<slam::YamlOverride>& overrides) {
  // ReadTextFile refuses FIFOs (open() would block) and folders.
  return ParseFlightPlan(slam::ReadTextFile(path), path, overrides);
}

}  // namespace ptisim::sim
