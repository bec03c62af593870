// The lattice tower, its insulator strings with fittings, the extra stands
// and the conductors. Tower frame: origin at the base centre, crossarms along
// x, conductors along y, z up.

#include <cmath>
#include <string>
#include <vector>

#include "sim/scene/mesh_builder.h"
#include "sim/scene/scene_assembler.h"
#include "sim/scene/scene_spec.h"
#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

// The four legs of a square frustum: corner k of the body at height z.
struct Body {
  double base_half, top_half, height;
  Vector3f Corner(int k, double z) const {
    const double h = base_half + (top_half - base_half) * (z / height);
    static const int sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
    return Vec3f(sx[k] * h, sy[k] * h, z);
  }
  double HalfWidth(double z) const {
    return base_half + (top_half - base_half) * (z / height);
  }
};

// Legs, horizontal struts and X bracing on all four faces.
void AddBody(const TowerSpec& t, const Body& body, MeshBuilder* steel) {
  const float leg = static_cast<float>(t.leg_m), brace = static_cast<float>(t.brace_m);
  const float thick = static_cast<float>(t.thickness_m);
  for (int p = 0; p < t.panels; ++p) {
    // Panels shorten towards the top, as on real towers.
    const auto level = [&](int i) {
      const double s = static_cast<double>(i) / t.panels;
      return body.height * (1.0 - std::pow(1.0 - s, 1.35));
    };
    const double z0 = level(p), z1 = level(p + 1);
    for (int k = 0; k < 4; ++k) {
      const Vector3f a0 = body.Corner(k, z0), a1 = body.Corner(k, z1);
      const Vector3f b0 = body.Corner((k + 1) % 4, z0), b1 = body.Corner((k + 1) % 4, z1);
      const Vector3f out = Vec3f(a0.x(), a0.y(), 0.0).normalized();
      const Vector3f face_out =
          (0.5f * (a0 + b0)).cwiseProduct(Vec3f(1, 1, 0)).normalized();
      steel->AddAngleMember(a0, a1, leg, thick, out);
      steel->AddAngleMember(a0, b1, brace, thick, face_out);
      steel->AddAngleMember(b0, a1, brace, thick, face_out);
      steel->AddAngleMember(a1, b1, brace, thick, face_out);
    }
  }
}

// A triangular lattice arm from the body face out to the tip at +-span.
// Returns the tip (where a string hangs) for each side.
std::vector<Vector3f> AddCrossarm(const TowerSpec& t, const Body& body,
                                  const CrossarmSpec& c, MeshBuilder* steel) {
  std::vector<Vector3f> tips;
  const float brace = static_cast<float>(t.brace_m),
              thick = static_cast<float>(t.thickness_m);
  const float chord = static_cast<float>(0.5 * (t.leg_m + t.brace_m));
  const double z = c.height_m, half_depth = 0.5 * c.depth_m;
  const double rise = std::min(c.depth_m * 0.9, body.height - z + c.depth_m);
  for (int side : {-1, 1}) {
    const double root_x = side * body.HalfWidth(z);
    const Vector3f tip = Vec3f(side * c.span_m, 0.0, z);
    const Vector3f root_front = Vec3f(root_x, -half_depth, z),
                   root_back = Vec3f(root_x, half_depth, z);
    const Vector3f root_top =
        Vec3f(side * body.HalfWidth(std::min(z + rise, body.height)), 0.0,
              std::min(z + rise, body.height));
    const Vector3f down = Vec3f(0, 0, -1), up = Vec3f(0, 0, 1);
    steel->AddAngleMember(root_front, tip, chord, thick, down);
    steel->AddAngleMember(root_back, tip, chord, thick, down);
    steel->AddAngleMember(root_top, tip, chord, thick, up);
    // Web: verticals and diagonals every ~depth along the arm.
    const int bays = std::max(
        2, static_cast<int>(std::round(std::abs(c.span_m - root_x) / (1.2 * c.depth_m))));
    for (int i = 0; i <= bays; ++i) {
      const float s = static_cast<float>(i) / bays;
      const Vector3f f = root_front + s * (tip - root_front);
      const Vector3f b = root_back + s * (tip - root_back);
      const Vector3f u = root_top + s * (tip - root_top);
      if (i < bays) {
        steel->AddAngleMember(f, b, brace, thick, down);
        steel->AddAngleMember(f, u, brace, thick, Vec3f(0, -1, 0));
        steel->AddAngleMember(b, u, brace, thick, Vec3f(0, 1, 0));
      }
      if (i > 0) {
        const float sp = static_cast<float>(i - 1) / bays;
        steel->AddAngleMember(root_front + sp * (tip - root_front), u, brace, thick,
                              Vec3f(0, -1, 0));
        steel->AddAngleMember(root_back + sp * (tip - root_back), u, brace, thick,
                              Vec3f(0, 1, 0));
      }
    }
    tips.push_back(tip);
  }
  return tips;
}

// Square pyramid from the body top to the apex (ground-wire peak).
void AddPeak(const TowerSpec& t, const Body& body, MeshBuilder* steel) {
  const Vector3f apex = Vec3f(0, 0, t.peak_height_m);
  const float leg = static_cast<float>(t.leg_m),
              thick = static_cast<float>(t.thickness_m);
  for (int k = 0; k < 4; ++k) {
    const Vector3f a = body.Corner(k, body.height),
                   b = body.Corner((k + 1) % 4, body.height);
    steel->AddAngleMember(a, apex, leg, thick, Vec3f(a.x(), a.y(), 0).normalized());
    steel->AddAngleMember(a, 0.5f * (b + apex), static_cast<float>(t.brace_m), thick,
                          (0.5f * (a + b)).cwiseProduct(Vec3f(1, 1, 0)).normalized());
  }
}

// Profile of one cap-and-pin disc, (radius, depth below the cap top), scaled
// from a 255 mm / 146 mm XP-70 disc: porcelain shed with two under-ribs.
std::vector<Vector2f> ShedProfile(float d, float pitch) {
  const float r = 0.5f * d, s = pitch / 0.146f;
  return {{0.046f * s, 0.040f * s}, {0.30f * r, 0.050f * s}, {0.70f * r, 0.068f * s},
          {0.97f * r, 0.086f * s},  {r, 0.094f * s},         {0.97f * r, 0.100f * s},
          {0.90f * r, 0.094f * s},  {0.84f * r, 0.096f * s}, {0.80f * r, 0.118f * s},
          {0.74f * r, 0.118f * s},  {0.66f * r, 0.100f * s}, {0.55f * r, 0.104f * s},
          {0.50f * r, 0.128f * s},  {0.44f * r, 0.128f * s}, {0.36f * r, 0.106f * s},
          {0.12f * r, 0.112f * s},  {0.04f * s, 0.118f * s}};
}

// Where a string ends: the clamp point, for conductors.
struct StringEnd {
  Vector3f bottom;
  Vector3f axis;
};

// A suspension string hanging from `top` along `axis` (unit, downward):
// link fitting, discs with caps and pins, suspension clamp.
StringEnd AddInsulatorString(const std::string& name, const InsulatorSpec& ins,
                             const Vector3f& top, const Vector3f& axis,
                             SceneAssembler* a) {
  const float pitch = static_cast<float>(ins.pitch_m);
  const float d = static_cast<float>(ins.disc_diameter_m);
  const float link = ins.fittings ? 0.09f * pitch / 0.146f : 0.0f;
  if (ins.fittings) {
    MeshBuilder fitting = a->NewMesh(name + "_link", a->NewInstance(),
                                     ObjectClass::kFitting, "fitting_steel");
    fitting.AddCylinder(top, top + link * axis, 0.012f, 10);
    fitting.AddCylinder(top + 0.3f * link * axis - 0.025f * AnyPerpendicular(axis),
                        top + 0.3f * link * axis + 0.025f * AnyPerpendicular(axis), 0.01f,
                        8);
  }
  const uint32_t id = a->NewInstance();
  MeshBuilder shed = a->NewMesh(name, id, ObjectClass::kInsulator, ins.material);
  MeshBuilder metal =
      a->NewMesh(name + "_caps", id, ObjectClass::kInsulator, "fitting_steel");
  const std::vector<Vector2f> profile = ShedProfile(d, pitch);
  const float s = pitch / 0.146f;
  const std::vector<Vector2f> cap = {{0.0f, 0.0f},
                                     {0.030f * s, 0.0f},
                                     {0.042f * s, 0.012f * s},
                                     {0.048f * s, 0.048f * s},
                                     {0.044f * s, 0.056f * s},
                                     {0.0f, 0.056f * s}};
  Vector3f disc_top = top + link * axis;
  for (int i = 0; i < ins.discs; ++i) {
    shed.AddLathe(disc_top, axis, profile, 36);
    metal.AddLathe(disc_top, axis, cap, 16);
    metal.AddCylinder(disc_top + 0.11f * s * axis, disc_top + pitch * axis, 0.009f * s, 8,
                      false);
    disc_top += pitch * axis;
  }
  Vector3f bottom = disc_top + 0.02f * s * axis;
  if (ins.fittings) {
    MeshBuilder clamp = a->NewMesh(name + "_clamp", a->NewInstance(),
                                   ObjectClass::kFitting, "fitting_steel");
    const Vector3f across = Vec3f(0, 1, 0);
    clamp.AddCylinder(disc_top, bottom + 0.03f * s * axis, 0.012f * s, 8);
    bottom += 0.05f * s * axis;
    clamp.AddCylinder(bottom - 0.09f * s * across, bottom + 0.09f * s * across, 0.03f * s,
                      12);
  }
  return {bottom, axis};
}

Vector3f TiltedDown(double tilt_deg) {
  const double t = tilt_deg * M_PI / 180.0;
  return Vec3f(0.0, std::sin(t), -std::cos(t));  // swings along the conductor (y)
}

void AddConductor(const ConductorSpec& c, const StringEnd& end, int index,
                  SceneAssembler* a) {
  MeshBuilder wire = a->NewMesh("conductor_" + std::to_string(index), a->NewInstance(),
                                ObjectClass::kConductor, "aluminium");
  for (int dir : {-1, 1}) {
    const Vector3f far = end.bottom + Vec3f(0.0, dir * c.length_m, -0.1 * c.sag_m);
    wire.AddTube(CatenaryPoints(end.bottom, far, static_cast<float>(c.sag_m), 24),
                 static_cast<float>(c.radius_m), 8);
    if (c.dampers) {
      // Stockbridge damper: clamp on the wire, messenger cable, two weights.
      MeshBuilder damper =
          a->NewMesh("damper_" + std::to_string(index) + (dir < 0 ? "a" : "b"),
                     a->NewInstance(), ObjectClass::kFitting, "fitting_steel");
      const Vector3f at =
          end.bottom + Vec3f(0.0, dir * std::min(1.2, 0.15 * c.length_m), 0.0);
      const float w = static_cast<float>(std::max(0.08, 20 * c.radius_m));
      damper.AddCylinder(at, at - Vec3f(0, 0, 0.6 * w), 0.15f * w, 8);
      const Vector3f m = at - Vec3f(0, 0, 0.6 * w);
      damper.AddCylinder(m - Vec3f(0, 1.6 * w, 0), m + Vec3f(0, 1.6 * w, 0), 0.05f * w,
                         6);
      damper.AddCylinder(m - Vec3f(0, 1.6 * w, 0), m - Vec3f(0, 0.8 * w, 0), 0.3f * w,
                         10);
      damper.AddCylinder(m + Vec3f(0, 0.8 * w, 0), m + Vec3f(0, 1.6 * w, 0), 0.3f * w,
                         10);
    }
  }
}

void AddStand(const StandSpec& st, const InsulatorSpec& ins, SceneAssembler* a) {
  MeshBuilder steel = a->NewMesh(st.name, a->NewInstance(), ObjectClass::kTower, "steel");
  const Vector3f base = st.base.cast<float>();
  const Vector3f top = base + Vec3f(0, 0, st.height_m + 0.05);
  const double yaw = st.yaw_deg * M_PI / 180.0;
  const Vector3f dir = Vec3f(-std::sin(yaw), std::cos(yaw), 0.0);
  const float w = 0.045f;
  steel.AddBox(base + Vec3f(-0.18, -0.18, 0),
               base + Vec3f(0.18, 0.18, 0.03));  // foot plate
  for (int k = 0; k < 4; ++k) {
    const float sx = (k == 0 || k == 3) ? 1.0f : -1.0f, sy = (k < 2) ? 1.0f : -1.0f;
    steel.AddAngleMember(base + Vec3f(sx * 0.12, sy * 0.12, 0.03),
                         top + Vec3f(sx * w, sy * w, 0), 0.025f, 0.003f,
                         Vec3f(sx, sy, 0).normalized());
  }
  const Vector3f arm_end = top + static_cast<float>(st.arm_m) * dir;
  steel.AddAngleMember(top, arm_end, 0.03f, 0.003f, Vec3f(0, 0, 1));
  steel.AddAngleMember(top - Vec3f(0, 0, 0.25), arm_end, 0.02f, 0.003f, Vec3f(0, 0, -1));
  AddInsulatorString(st.name + "_insulator", ins, arm_end, Vec3f(0, 0, -1), a);
}

}  // namespace

void AddTower(const SceneSpec& spec, SceneAssembler* a) {
  const TowerSpec& t = spec.tower;
  MeshBuilder steel = a->NewMesh("tower", a->NewInstance(), ObjectClass::kTower, "steel");
  const Body body{0.5 * t.base_width_m, 0.5 * t.top_width_m, t.body_height_m};
  AddBody(t, body, &steel);
  if (t.peak_height_m > t.body_height_m + 1e-6) AddPeak(t, body, &steel);

  std::vector<Vector3f> hang_points;
  for (const CrossarmSpec& c : t.crossarms) {
    const std::vector<Vector3f> tips = AddCrossarm(t, body, c, &steel);
    if (c.strings) hang_points.insert(hang_points.end(), tips.begin(), tips.end());
  }
  if (t.peak_string && t.peak_height_m > t.body_height_m) {
    // A short arm off the peak carries the third phase (T-type top string).
    const double z = t.body_height_m + 0.5 * (t.peak_height_m - t.body_height_m);
    const Vector3f root = Vec3f(0, 0, z),
                   tip = Vec3f(0.0, -0.6 * t.crossarms.front().span_m, z);
    steel.AddAngleMember(root, tip, static_cast<float>(t.leg_m),
                         static_cast<float>(t.thickness_m), Vec3f(0, 0, 1));
    hang_points.push_back(tip);
  }
  int index = 0;
  for (const Vector3f& p : hang_points) {
    const std::string name = "insulator_" + std::to_string(index);
    const StringEnd end =
        AddInsulatorString(name, t.insulator, p, TiltedDown(t.insulator.tilt_deg), a);
    if (spec.conductors.enabled) AddConductor(spec.conductors, end, index, a);
    ++index;
  }
  if (spec.conductors.ground_wire && t.peak_height_m > t.body_height_m) {
    ConductorSpec shield = spec.conductors;
    shield.radius_m *= 0.6;
    shield.dampers = false;
    AddConductor(shield, StringEnd{Vec3f(0, 0, t.peak_height_m), Vec3f(0, 0, -1)}, index,
                 a);
  }
}

void AddStands(const SceneSpec& spec, SceneAssembler* a) {
  if (spec.stands.empty()) return;
  // Stands differ in placement only: the first one's triangles, times their
  // number, is what they all need. Refused before the others are built.
  const size_t before = a->TriangleCount();
  AddStand(spec.stands[0], spec.tower.insulator, a);
  const size_t per_stand = a->TriangleCount() - before;
  if (before + per_stand * spec.stands.size() > kMaxSceneTriangles) {
    throw slam::InputError(
        slam::InputLocation{spec.file, 0, 0, "stands"},
        std::to_string(spec.stands.size()) + " stands of " + std::to_string(per_stand) +
            " triangles each would take the scene past " +
            std::to_string(kMaxSceneTriangles) + " triangles; use fewer stands or discs");
  }
  for (size_t i = 1; i < spec.stands.size(); ++i) {
    AddStand(spec.stands[i], spec.tower.insulator, a);
  }
}

}  // namespace ptisim::sim
