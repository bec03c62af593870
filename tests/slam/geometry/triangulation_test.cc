#include "slam/geometry/triangulation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/slam/geometry/synthetic_two_view.h"

namespace ptisim::slam {
namespace {

using testing::MotionFromCenter;

// Ray of camera `cam_from_world` towards `point_world` (normalised plane).
Eigen::Vector3d RayTo(const Rigid3d& cam_from_world, const Eigen::Vector3d& point_world) {
  const Eigen::Vector3d p = cam_from_world * point_world;
  return p / p.z();
}

TEST(TriangulatePoint, RecoversExactPointFromTwoGeneralViews) {
  const Rigid3d cam1_from_world =
      MotionFromCenter(Eigen::Vector3d(-1, 0.5, 0), 20, Eigen::Vector3d(0.3, 1, 0));
  const Rigid3d cam2_from_world =
      MotionFromCenter(Eigen::Vector3d(2, -0.3, 0.4), -15, Eigen::Vector3d(0.1, 1, 0.2));
  for (const Eigen::Vector3d& point :
       {Eigen::Vector3d(0.2, -0.4, 6.0), Eigen::Vector3d(-1.5, 1.0, 3.0),
        Eigen::Vector3d(3.0, 2.0, 40.0)}) {
    const auto x =
        TriangulatePoint(cam1_from_world, cam2_from_world, RayTo(cam1_from_world, point),
                         RayTo(cam2_from_world, point));
    ASSERT_TRUE(x.has_value());
    EXPECT_LT((*x - point).norm(), 1e-9 * point.norm());
  }
}

TEST(TriangulatePoint, RayNeedNotBeOnUnitPlane) {
  const Rigid3d cam1_from_world;
  const Rigid3d cam2_from_world =
      MotionFromCenter(Eigen::Vector3d(1, 0, 0), 5, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d point(0.5, 0.2, 5.0);
  const auto x = TriangulatePoint(cam1_from_world, cam2_from_world,
                                  -3.0 * RayTo(cam1_from_world, point),
                                  0.25 * RayTo(cam2_from_world, point));
  ASSERT_TRUE(x.has_value());
  EXPECT_LT((*x - point).norm(), 1e-9);
}

TEST(TriangulatePoint, RefusesZeroBaselineAndPointsAtInfinity) {
  // Same centre, consistent rays (pure rotation): every point on the ray fits.
  const Rigid3d cam1_from_world;
  const Rigid3d rotated =
      MotionFromCenter(Eigen::Vector3d::Zero(), 10, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d point(0.3, -0.2, 4.0);
  EXPECT_FALSE(TriangulatePoint(cam1_from_world, rotated, RayTo(cam1_from_world, point),
                                RayTo(rotated, point))
                   .has_value());
  // A real baseline but parallel rays: the point is at infinity.
  const Rigid3d shifted =
      MotionFromCenter(Eigen::Vector3d(1, 0, 0), 0, Eigen::Vector3d::UnitY());
  EXPECT_FALSE(TriangulatePoint(cam1_from_world, shifted, Eigen::Vector3d(0.1, 0.2, 1),
                                Eigen::Vector3d(0.1, 0.2, 1))
                   .has_value());
  EXPECT_FALSE(TriangulatePoint(cam1_from_world, shifted, Eigen::Vector3d(NAN, 0, 1),
                                Eigen::Vector3d(0.1, 0.2, 1))
                   .has_value());
}

TEST(ParallaxCosine, MatchesClosedForm) {
  // Centres at (+-1, 0, 0), point at (0, 0, 1): rays at 45 deg each, 90 apart.
  EXPECT_NEAR(ParallaxCosine(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-1, 0, 0),
                             Eigen::Vector3d(1, 0, 0)),
              0.0, 1e-15);
  // Point at distance sqrt(3) on the bisector: 60 deg.
  EXPECT_NEAR(ParallaxCosine(Eigen::Vector3d(0, 0, std::sqrt(3.0)),
                             Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0)),
              0.5, 1e-15);
  EXPECT_EQ(ParallaxCosine(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0),
                           Eigen::Vector3d(-1, 0, 0)),
            1.0);
}

TEST(CheckTwoViewPoint, GatesDepthAndReprojectionError) {
  const Camera camera;
  const Rigid3d cam1_from_world;
  const Rigid3d cam2_from_world =
      MotionFromCenter(Eigen::Vector3d(1, 0, 0), 3, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d point(0.4, -0.3, 5.0);
  const Eigen::Vector2d u1 = ProjectPinhole(camera, cam1_from_world * point);
  const Eigen::Vector2d u2 = ProjectPinhole(camera, cam2_from_world * point);
  EXPECT_TRUE(
      CheckTwoViewPoint(camera, cam1_from_world, cam2_from_world, point, u1, u2, 1, 1));
  // 2 px off: 4 < 5.991 passes at sigma 1; 3 px off: 9 > 5.991 fails; with
  // sigma^2 = 1.44 (octave 1) the gate is 8.63 px^2, 3 px still fails.
  const Eigen::Vector2d two(2, 0), three(0, 3);
  EXPECT_TRUE(CheckTwoViewPoint(camera, cam1_from_world, cam2_from_world, point, u1 + two,
                                u2, 1, 1));
  EXPECT_FALSE(CheckTwoViewPoint(camera, cam1_from_world, cam2_from_world, point, u1,
                                 u2 + three, 1, 1));
  EXPECT_FALSE(CheckTwoViewPoint(camera, cam1_from_world, cam2_from_world, point, u1,
                                 u2 + three, 1, 1.44));
  EXPECT_TRUE(CheckTwoViewPoint(camera, cam1_from_world, cam2_from_world, point, u1,
                                u2 + three, 1, 1.44, kChi2TwoDof99));
  // Mirrored point behind both cameras projects onto the same pixels in
  // camera 1 but must fail the depth test.
  EXPECT_FALSE(
      CheckTwoViewPoint(camera, cam1_from_world, cam1_from_world, -point, u1, u1, 1, 1));
}

TEST(SquaredReprojectionError, InfiniteBehindCamera) {
  const Camera camera;
  EXPECT_TRUE(std::isinf(SquaredReprojectionErrorPx2(camera, Eigen::Vector3d(0, 0, -1),
                                                     Eigen::Vector2d(0, 0))));
  EXPECT_NEAR(SquaredReprojectionErrorPx2(camera, Eigen::Vector3d(0, 0, 2),
                                          Eigen::Vector2d(camera.cx + 3, camera.cy + 4)),
              25.0, 1e-12);
}

}  // namespace
}  // namespace ptisim::slam
