#include "slam/core/geodetic.h"

#include <GeographicLib/LocalCartesian.hpp>

namespace ptisim::slam {

struct EnuFrame::Impl {
  GeographicLib::LocalCartesian projection;
};

EnuFrame::EnuFrame(const Wgs84& origin)
    : origin_(origin),
      impl_(std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(
          origin.latitude_deg, origin.longitude_deg, origin.altitude_m)})) {}

EnuFrame::~EnuFrame() = default;
EnuFrame::EnuFrame(const EnuFrame& other) : EnuFrame(other.origin_) {}
EnuFrame& EnuFrame::operator=(const EnuFrame& other) {
  if (this != &other) *this = EnuFrame(other.origin_);
  return *this;
}

Wgs84 EnuFrame::ToWgs84(const Eigen::Vector3d& enu) const {
  Wgs84 out;
  impl_->projection.Reverse(enu.x(), enu.y(), enu.z(), out.latitude_deg,
                            out.longitude_deg, out.altitude_m);
  return out;
}

Eigen::Vector3d EnuFrame::FromWgs84(const Wgs84& p) const {
  Eigen::Vector3d enu;
  impl_->projection.Forward(p.latitude_deg, p.longitude_deg, p.altitude_m, enu.x(),
                            enu.y(), enu.z());
  return enu;
}

}  // namespace ptisim::slam
