#pragma once
// Number formatting for the messages of sim/flight errors (internal).

#include <sstream>
#include <string>

#include <Eigen/Core>

namespace ptisim::sim::flight_internal {

// A number with up to 4 significant decimals, e.g. "2.5", "12.34".
inline std::string Num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << v;
  std::string out = s.str();
  while (out.size() > 1 && out.back() == '0') out.pop_back();
  if (!out.empty() && out.back() == '.') out.pop_back();
  return out;
}

// "[x, y, z]" with Num() entries.
inline std::string Vec(const Eigen::Vector3d& p) {
  return "[" + Num(p.x()) + ", " + Num(p.y()) + ", " + Num(p.z()) + "]";
}

}  // namespace ptisim::sim::flight_internal
