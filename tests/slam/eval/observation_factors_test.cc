#include "slam/eval/observation_factors.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ptisim::slam {
namespace {

// A camera 4 m from its object along x; the estimate puts the camera 0.3 m
// off sideways and the object 0.1 m farther along the estimated line.
ObservationGeometry SideStep() {
  ObservationGeometry g;
  g.camera_true = {0, 0, 0};
  g.object_true = {4, 0, 0};
  g.camera_est = {0, 0.3, 0};
  g.object_est = {4.1, 0.3, 0};
  g.batch_cameras_true = {{0, 0, 0}, {0.5, 0, 0}, {0, -1.2, 0.5}};
  g.object_px = {323, 236};
  g.image_centre_px = {320, 240};
  return g;
}

TEST(MeasureObservation, EachFactorHasItsClosedForm) {
  const ObservationFactors f = MeasureObservation(SideStep());
  EXPECT_NEAR(f.depth_error_m, 0.1, 1e-12);
  EXPECT_NEAR(f.location_error_m, std::hypot(0.1, 0.3), 1e-12);
  EXPECT_NEAR(f.slam_location_error_m, 0.3, 1e-12);
  EXPECT_NEAR(f.slam_orientation_error_deg, 0.0, 1e-12);  // parallel lines
  EXPECT_NEAR(f.distance_m, 4.0, 1e-12);
  EXPECT_NEAR(f.centre_offset_px, 5.0, 1e-12);
  EXPECT_NEAR(f.keyframe_movement_m, 1.3, 1e-12);
}

TEST(MeasureObservation, OrientationErrorIsTheAngleBetweenTheLines) {
  ObservationGeometry g = SideStep();
  g.camera_est = g.camera_true;
  g.object_est = {4, 4, 0};  // seen 45 degrees off
  const ObservationFactors f = MeasureObservation(g);
  EXPECT_NEAR(f.slam_orientation_error_deg, 45.0, 1e-9);
  EXPECT_NEAR(f.slam_location_error_m, 0.0, 1e-12);
  EXPECT_NEAR(f.depth_error_m, 4 * std::sqrt(2.0) - 4, 1e-12);
}

TEST(Correlation, IsOneForALineMinusOneForItsMirrorAndNoneWithoutSpread) {
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_NEAR(*Correlation(x, {3, 5, 7, 9}), 1.0, 1e-12);
  EXPECT_NEAR(*Correlation(x, {-1, -2, -3, -4}), -1.0, 1e-12);
  EXPECT_FALSE(Correlation(x, {2, 2, 2, 2}).has_value());
  EXPECT_FALSE(Correlation({1, 2}, {1, 2}).has_value());
}

TEST(Correlation, MatchesItsClosedFormOnUnevenData) {
  // x = 1..5, y = 2 4 5 4 5: sxy = 6, sxx = 10, syy = 6 - r = 6 / sqrt(60).
  EXPECT_NEAR(*Correlation({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}), 6.0 / std::sqrt(60.0),
              1e-12);
}

}  // namespace
}  // namespace ptisim::slam
