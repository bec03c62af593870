#pragma once
// East-North-Up coordinates about a WGS84 origin, through GeographicLib.
// Shared by the simulator (ground truth) and slam/geo (estimates).

#include <memory>

#include <Eigen/Core>

namespace ptisim::slam {

// A WGS84 geodetic position.
struct Wgs84 {
  double latitude_deg = 0.0;   // degrees north
  double longitude_deg = 0.0;  // degrees east
  double altitude_m = 0.0;     // height above the ellipsoid, metres
};

// Local tangent-plane frame (x east, y north, z up) at an origin.
class EnuFrame {
 public:
  explicit EnuFrame(const Wgs84& origin);
  ~EnuFrame();
  EnuFrame(const EnuFrame& other);
  EnuFrame& operator=(const EnuFrame& other);

  Wgs84 ToWgs84(const Eigen::Vector3d& enu_m) const;
  Eigen::Vector3d FromWgs84(const Wgs84& position) const;
  const Wgs84& origin() const { return origin_; }

 private:
  struct Impl;
  Wgs84 origin_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptisim::slam
