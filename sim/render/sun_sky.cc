#include "sim/render/sun_sky.h"

#include <algorithm>
#include <cmath>

namespace ptisim::sim {

double SunSky::SunElevationDeg() const {
  const Eigen::Vector3d d = sun_direction.normalized();
  return std::asin(std::clamp(d.z(), -1.0, 1.0)) * 180.0 / M_PI;
}

Eigen::Vector3d SunDirectionFromAzEl(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * M_PI / 180.0, el = elevation_deg * M_PI / 180.0;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

}  // namespace ptisim::sim
