#include "sim/flight/checkpoint_auto.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sim/flight/attitude.h"
#include "sim/flight/messages.h"
#include "slam/core/angles.h"

namespace ptisim::sim {
namespace {

using flight_internal::Num;
using flight_internal::Vec;

// The tower frame of scenes/README.md: crossarms along +x, the line along
// +y, origin at the base centre. Its "front" is -y (across the line). The
// scene builder rotates it into ENU by (90 - heading) about +z.
struct TowerFrame {
  double yaw_rad = 0.0;
  Eigen::Vector3d ToEnu(const Eigen::Vector3d& p) const {
    return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * p;
  }
  Eigen::Vector3d ToTower(const Eigen::Vector3d& p) const {
    return Eigen::AngleAxisd(-yaw_rad, Eigen::Vector3d::UnitZ()) * p;
  }
};

// Horizontal extent of the structure (tower frame) in height bins, so a
// candidate inside the hollow lattice or between arms can be refused fast.
class SlabBounds {
 public:
  SlabBounds(const Scene& scene, const TowerFrame& frame, double bin_m) : bin_m_(bin_m) {
    for (const Mesh& m : scene.meshes) {
      if (!IsInspectedStructure(m.object_class)) continue;
      for (const Eigen::Vector3f& v : m.positions) {
        const Eigen::Vector3d p = frame.ToTower(v.cast<double>());
        const int bin = std::max(0, static_cast<int>(std::floor(p.z() / bin_m_)));
        if (bin >= static_cast<int>(lo_.size())) {
          lo_.resize(bin + 1, Eigen::Vector2d::Constant(kInf));
          hi_.resize(bin + 1, Eigen::Vector2d::Constant(-kInf));
        }
        lo_[bin] = lo_[bin].cwiseMin(p.head<2>());
        hi_[bin] = hi_[bin].cwiseMax(p.head<2>());
      }
    }
  }
  // True when p (tower frame) is within `pad` of the structure's box of the
  // heights [p.z - pad, p.z + pad].
  bool Inside(const Eigen::Vector3d& p, double pad) const {
    const int b0 = std::max(0, static_cast<int>(std::floor((p.z() - pad) / bin_m_)));
    const int b1 = static_cast<int>(std::floor((p.z() + pad) / bin_m_));
    for (int b = b0; b <= b1 && b < static_cast<int>(lo_.size()); ++b) {
      if ((p.head<2>().array() > lo_[b].array() - pad).all() &&
          (p.head<2>().array() < hi_[b].array() + pad).all())
        return true;
    }
    return false;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double bin_m_;
  std::vector<Eigen::Vector2d> lo_, hi_;
};

// What one hover point examines (tower frame).
struct Target {
  std::string name;
  Eigen::Vector3d point;       // what is examined; the search starts here
  Eigen::Vector3d look;        // where the camera looks
  Eigen::Vector2d direction;   // preferred horizontal direction target -> camera
  double elevation_deg = 0.0;  // preferred elevation of the camera seen from the target
  double start_m = 1.0;        // first distance tried
};

Eigen::Vector2d Turn(const Eigen::Vector2d& v, double deg) {
  const double a = deg * kDegToRad;
  return {std::cos(a) * v.x() - std::sin(a) * v.y(),
          std::sin(a) * v.x() + std::cos(a) * v.y()};
}

// Outward from the tower axis through p, turned towards the front (-y) by
// up to az_deg.
Eigen::Vector2d OutwardView(const Eigen::Vector3d& p, double az_deg) {
  const Eigen::Vector2d front(0.0, -1.0);
  if (p.head<2>().norm() < 1e-3) return front;
  const Eigen::Vector2d r = p.head<2>().normalized();
  const double angle = std::acos(std::clamp(r.dot(front), -1.0, 1.0)) / kDegToRad;
  const double turn = std::min(az_deg, angle);
  const Eigen::Vector2d a = Turn(r, turn), b = Turn(r, -turn);
  return a.dot(front) > b.dot(front) ? a : b;
}

struct Search {
  const DistanceQuery& distance;
  const TowerFrame& frame;
  const SlabBounds& slabs;
  const AutoCheckpointOptions& options;
  double safety;
};

// The first candidate around the target that is outside the structure's
// slab box and keeps (1 + margin) x safety from all geometry (ENU result).
std::optional<Eigen::Vector3d> FindHoverPosition(const Target& t, const Search& s) {
  const double need = s.safety * (1.0 + s.options.margin);
  // Nearest first: every direction is tried at a distance before moving out.
  for (double r = t.start_m; r <= 3.0 * t.start_m; r *= 1.15) {
    for (double extra_el : {0.0, 15.0, 30.0, -15.0}) {
      for (double turn : {0.0, 20.0, -20.0, 40.0, -40.0, 60.0, -60.0, 90.0, -90.0}) {
        const double el = (t.elevation_deg + extra_el) * kDegToRad;
        const Eigen::Vector2d h = Turn(t.direction, turn);
        const Eigen::Vector3d dir(std::cos(el) * h.x(), std::cos(el) * h.y(),
                                  std::sin(el));
        const Eigen::Vector3d c = t.point + r * dir;
        if (c.z() < s.safety || s.slabs.Inside(c, s.safety)) continue;
        const Eigen::Vector3d enu = s.frame.ToEnu(c);
        if (s.distance(enu, 2.0 * need) >= need) return enu;
      }
    }
  }
  return std::nullopt;
}

// Axis-aligned bounds of one instance's vertices (tower frame).
void InstanceBounds(const Scene& scene, uint32_t id, const TowerFrame& frame,
                    Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  lo->setConstant(std::numeric_limits<double>::infinity());
  hi->setConstant(-std::numeric_limits<double>::infinity());
  for (const Mesh& m : scene.meshes) {
    if (m.instance_id != id) continue;
    for (const Eigen::Vector3f& v : m.positions) {
      const Eigen::Vector3d p = frame.ToTower(v.cast<double>());
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    }
  }
}

bool Includes(const AutoCheckpointOptions& o, const std::string& group) {
  return std::find(o.include.begin(), o.include.end(), group) != o.include.end();
}

// A string, fitting or view target looking at its own point.
Target ViewOf(const std::string& name, const Eigen::Vector3d& p,
              const Eigen::Vector2d& dir, double elevation_deg, double start_m) {
  return Target{name, p, p, dir, elevation_deg, start_m};
}

}  // namespace

bool AutoCheckpointOptions::Check() const {
  for (const std::string& g : include) {
    if (g != "overview" && g != "top" && g != "insulators" && g != "fittings" &&
        g != "body" && g != "line")
      return false;
  }
  return safety_distance_m > 0.0 && hover_s >= 0.0 && margin >= 0.0 && margin <= 2.0 &&
         step_m > 0.0 && std::abs(view_azimuth_deg) <= 90.0 && !include.empty();
}

namespace {

struct Side {
  std::vector<Target> strings;
  std::vector<Target> fittings;  // clamp then damper
};

// Strings on one side (sorted top down) and the clamp and damper of its
// lowest string (Figure 2: I and J).
Side CollectSide(const Scene& scene, const TowerFrame& frame,
                 const std::vector<const Component*>& strings, double standoff,
                 double az_deg) {
  Side side;
  std::vector<std::pair<double, const Component*>> sorted;
  for (const Component* c : strings)
    sorted.push_back({-frame.ToTower(c->centroid_enu).z(), c});
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [z, c] : sorted) {
    const Eigen::Vector3d p = frame.ToTower(c->centroid_enu);
    side.strings.push_back(ViewOf(c->name, p, OutwardView(p, az_deg), 0.0, standoff));
  }
  if (sorted.empty()) return side;
  const Component* lowest = sorted.back().second;
  const Component* clamp = nullptr;
  const Component* damper = nullptr;
  double damper_d = std::numeric_limits<double>::infinity();
  for (const Component& c : scene.components) {
    if (c.name == lowest->name + "_clamp") clamp = &c;
  }
  const Eigen::Vector3d near = clamp ? clamp->centroid_enu : lowest->centroid_enu;
  for (const Component& c : scene.components) {
    const double d = (c.centroid_enu - near).norm();
    if (c.name.rfind("damper", 0) == 0 && d < damper_d) damper = &c, damper_d = d;
  }
  for (const Component* f : {clamp, damper}) {
    if (f == nullptr) continue;
    const Eigen::Vector3d p = frame.ToTower(f->centroid_enu);
    side.fittings.push_back(ViewOf(f->name, p, OutwardView(p, az_deg), 0.0, standoff));
  }
  return side;
}

// Targets in tour order (tower frame): overview, top, centre strings, left
// side top down, its fittings, body, right fittings, right side bottom up,
// line view.
std::vector<Target> CollectTargets(const Scene& scene, const TowerFrame& frame,
                                   const AutoCheckpointOptions& o, double standoff) {
  const Component* tower = nullptr;
  for (const Component& c : scene.components) {
    if (c.object_class == ObjectClass::kTower && (!tower || c.length_m > tower->length_m))
      tower = &c;
  }
  if (tower == nullptr)
    throw slam::InputError(o.where, "scene '" + scene.name + "' has no tower component");
  Eigen::Vector3d lo, hi;
  InstanceBounds(scene, tower->instance_id, frame, &lo, &hi);
  const double height = hi.z();
  const Eigen::Vector2d front(0.0, -1.0);

  std::vector<const Component*> left, right, centre;
  for (const Component& c : scene.components) {
    if (c.object_class != ObjectClass::kInsulator) continue;
    const double x = frame.ToTower(c.centroid_enu).x();
    (x < -0.02 * height ? left : x > 0.02 * height ? right : centre).push_back(&c);
  }
  const Side l = CollectSide(scene, frame, left, standoff, o.view_azimuth_deg);
  const Side r = CollectSide(scene, frame, right, standoff, o.view_azimuth_deg);
  const Side c = CollectSide(scene, frame, centre, standoff, o.view_azimuth_deg);

  std::vector<Target> out;
  auto add = [&](const std::string& group, const std::vector<Target>& ts) {
    if (Includes(o, group)) out.insert(out.end(), ts.begin(), ts.end());
  };
  const double overview =
      o.overview_distance_m > 0.0 ? o.overview_distance_m : 1.1 * height;
  add("overview",
      {ViewOf("overview", Eigen::Vector3d(0, 0, 0.5 * height), front, 12.0, overview)});
  add("top",
      {ViewOf("tower_top", Eigen::Vector3d(0, 0, 0.95 * height), front, 20.0, standoff)});
  add("insulators", c.strings);
  add("insulators", l.strings);
  add("fittings", l.fittings);
  add("body",
      {ViewOf("tower_body", Eigen::Vector3d(0, 0, 0.35 * height), front, 0.0, standoff)});
  add("fittings", {r.fittings.rbegin(), r.fittings.rend()});
  add("insulators", {r.strings.rbegin(), r.strings.rend()});
  Target line{"line_corridor",
              Eigen::Vector3d(0, 0, height),
              Eigen::Vector3d(0, 3.0 * height, 0.6 * height),
              front,
              40.0,
              1.5 * standoff};
  add("line", {line});
  return out;
}

std::string Letter(size_t i) {
  return i < 26 ? std::string(1, static_cast<char>('A' + i)) : "Z" + std::to_string(i);
}

// Yaw and pitch (degrees) of a camera at `from` looking at `to`.
void AimDeg(const Eigen::Vector3d& from, const Eigen::Vector3d& to, Checkpoint* p) {
  const Attitude a = LookAtAttitude(from, Eigen::Vector3d::Zero(), to);
  p->yaw_deg = a.yaw.v / kDegToRad;
  p->pitch_deg = a.pitch.v / kDegToRad;
}

TowerFrame FrameOf(const Scene& scene) {
  return TowerFrame{(90.0 - scene.anchor.heading_deg) * kDegToRad};
}

}  // namespace

std::vector<Checkpoint> GenerateCheckpoints(const Scene& scene,
                                            const DistanceQuery& distance,
                                            const AutoCheckpointOptions& o) {
  const double safety = o.safety_distance_m;
  const double standoff = o.standoff_m > 0.0 ? o.standoff_m : 1.6 * safety;
  const TowerFrame frame = FrameOf(scene);
  const SlabBounds slabs(scene, frame, 0.5 * safety);
  const Search search{distance, frame, slabs, o, safety};
  std::vector<Checkpoint> points;
  for (const Target& t : CollectTargets(scene, frame, o, standoff)) {
    const std::optional<Eigen::Vector3d> at = FindHoverPosition(t, search);
    if (!at) {
      throw slam::InputError(
          o.where, "no hover point for target '" + t.name + "' keeps " +
                       Num(safety * (1.0 + o.margin)) + " m from the geometry within " +
                       Num(3.0 * t.start_m) + " m of it (try a larger standoff_m)");
    }
    Checkpoint p;
    p.name = Letter(points.size()) + "_" + t.name;
    p.target = t.name;
    p.position = *at;
    p.hover_s = o.hover_s;
    p.where = o.where;
    p.look_at = frame.ToEnu(t.look);
    AimDeg(p.position, *p.look_at, &p);
    points.push_back(p);
  }
  if (points.empty()) throw slam::InputError(o.where, "no targets found in the scene");
  return points;
}

namespace {

struct Router {
  const DistanceQuery& distance;
  const TowerFrame& frame;
  const SlabBounds& slabs;
  const AutoCheckpointOptions& o;
  std::vector<Checkpoint>* out;

  double SegmentClearance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const double need = o.safety_distance_m * (1.0 + 0.5 * o.margin);
    return ClosestOnSegment(a, b, distance, o.step_m, 2.0 * need).distance_m;
  }

  // Directions (tower frame, unit, across the segment) to push a via point
  // from m: away from the nearest surface (distance gradient), outward from
  // the tower axis, up, and sideways both ways.
  std::vector<Eigen::Vector3d> PushDirections(const Eigen::Vector3d& m,
                                              const Eigen::Vector3d& along) const {
    const double h = 0.1 * o.safety_distance_m, cap = 4.0 * o.safety_distance_m;
    Eigen::Vector3d gradient;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(i);
      gradient[i] = distance(frame.ToEnu(m + e), cap) - distance(frame.ToEnu(m - e), cap);
    }
    const Eigen::Vector3d radial = m.head<2>().norm() > 1e-3
                                       ? Eigen::Vector3d(m.x(), m.y(), 0.0).normalized()
                                       : Eigen::Vector3d(0.0, -1.0, 0.0);
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d side = up.cross(radial);
    std::vector<Eigen::Vector3d> dirs;
    for (const Eigen::Vector3d& d : {gradient, radial, up, side, Eigen::Vector3d(-side),
                                     Eigen::Vector3d(radial + up)}) {
      const Eigen::Vector3d across = d - d.dot(along) * along;
      if (across.norm() > 1e-3 * d.norm() && d.norm() > 1e-9)
        dirs.push_back(across.normalized());
    }
    return dirs;
  }

  Checkpoint MakeVia(const Checkpoint& a, const Checkpoint& b, const Eigen::Vector3d& enu,
                     const std::string& label) {
    Checkpoint via = b;
    via.name = label + " via";  // numbered in route order by RouteAroundGeometry
    via.target.clear();
    via.via = true;
    via.hover_s = 0.0;
    via.position = enu;
    via.look_at.reset();
    if (a.look_at && b.look_at) {
      // Aim between the two targets, so the structure stays in view over a
      // detour that climbs over it (halving the angles can look away).
      const Eigen::Vector3d look = 0.5 * (*a.look_at + *b.look_at);
      if ((look - enu).head<2>().norm() > 1e-3) {
        via.look_at = look;
        AimDeg(enu, look, &via);
        return via;
      }
    }
    via.yaw_deg =
        a.yaw_deg + 0.5 * WrapAngle((b.yaw_deg - a.yaw_deg) * kDegToRad) / kDegToRad;
    via.pitch_deg = 0.5 * (a.pitch_deg + b.pitch_deg);
    return via;
  }

  // Appends the via points needed between a and b (not a or b themselves);
  // `label` names the planned transit ("F>G").
  void Detour(const Checkpoint& a, const Checkpoint& b, const std::string& label,
              int depth) {
    const double safety = o.safety_distance_m;
    const double need = safety * (1.0 + 0.5 * o.margin);
    const Clearance c =
        ClosestOnSegment(a.position, b.position, distance, o.step_m, 2.0 * need);
    if (c.distance_m >= need) return;
    const Eigen::Vector3d m = frame.ToTower(c.position);
    const Eigen::Vector3d along = frame.ToTower(b.position - a.position).normalized();
    // The nearest push that clears both halves wins; otherwise the push
    // with the best clearance is refined by recursion.
    std::optional<Eigen::Vector3d> best;
    double best_score = -1.0;
    for (int k = 1; k <= 16 && best_score < need; ++k) {
      for (const Eigen::Vector3d& dir : PushDirections(m, along)) {
        const Eigen::Vector3d v = m + k * 0.5 * safety * dir;
        if (v.z() < safety || slabs.Inside(v, safety)) continue;
        const Eigen::Vector3d enu = frame.ToEnu(v);
        if (distance(enu, 2.0 * safety) < safety * (1.0 + o.margin)) continue;
        const double score = std::min(SegmentClearance(a.position, enu),
                                      SegmentClearance(enu, b.position));
        if (score > best_score) best = enu, best_score = score;
        if (score >= need) break;
      }
    }
    if (!best || (best_score < need && depth >= 4)) {
      throw slam::InputError(b.where, "transit from '" + a.name + "' to '" + b.name +
                                          "' passes " + Num(c.distance_m) +
                                          " m from the geometry at " + Vec(c.position) +
                                          "; no detour found");
    }
    const Checkpoint via = MakeVia(a, b, *best, label);
    Detour(a, via, label, depth + 1);
    out->push_back(via);
    Detour(via, b, label, depth + 1);
  }
};

}  // namespace

std::vector<Checkpoint> RouteAroundGeometry(const std::vector<Checkpoint>& points,
                                            const Scene& scene,
                                            const DistanceQuery& distance,
                                            const AutoCheckpointOptions& o) {
  const TowerFrame frame = FrameOf(scene);
  const SlabBounds slabs(scene, frame, 0.5 * o.safety_distance_m);
  std::vector<Checkpoint> out;
  Router router{distance, frame, slabs, o, &out};
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      const size_t first = out.size();
      router.Detour(points[i - 1], points[i], points[i - 1].name + ">" + points[i].name,
                    0);
      for (size_t k = first; k < out.size(); ++k)
        out[k].name += " " + std::to_string(k - first + 1);
    }
    out.push_back(points[i]);
  }
  return out;
}

}  // namespace ptisim::sim
