#pragma once
// Degree/radian conversion factors, for code that reads angles in degrees
// from YAML and computes in radians.

#include <cmath>

namespace ptisim {

inline constexpr double kDegToRad = M_PI / 180.0;
inline constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace ptisim
