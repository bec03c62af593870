#pragma once
// Pi as a float, and degree/radian conversion factors for code that reads
// angles in degrees from YAML and computes in radians.

#include <cmath>

namespace ptisim {

// For float geometry (shading, textures).
inline constexpr float kPiF = static_cast<float>(M_PI);

inline constexpr double kDegToRad = M_PI / 180.0;
inline constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace ptisim
