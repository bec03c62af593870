#include "slam/core/geodetic.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ptisim::slam {
namespace {

TEST(EnuFrame, RoundTripAndKnownOffsets) {
  const EnuFrame frame(Wgs84{30.5284, 114.3566, 42.0});
  const Eigen::Vector3d enu(12.5, -7.25, 3.0);
  const Wgs84 g = frame.ToWgs84(enu);
  EXPECT_NEAR((frame.FromWgs84(g) - enu).norm(), 0.0, 1e-8);
  // 1 m north is 1/111 km of latitude, to about 0.5 %.
  const Wgs84 north = frame.ToWgs84({0.0, 1.0, 0.0});
  EXPECT_NEAR((north.latitude_deg - 30.5284) * 110850.0, 1.0, 0.01);
  EXPECT_NEAR(frame.ToWgs84({0, 0, 10}).altitude_m, 52.0, 1e-6);
}

}  // namespace
}  // namespace ptisim::slam
