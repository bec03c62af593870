#include "slam/core/camera.h"

#include <gtest/gtest.h>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

Camera DistortedCamera() {
  Camera c = Camera::FromFov(640, 480, 70.0);
  c.k1 = -0.28;
  c.k2 = 0.09;
  c.p1 = 0.0012;
  c.p2 = -0.0007;
  c.k3 = -0.01;
  return c;
}

TEST(Camera, FromFovGivesTheFieldOfView) {
  const Camera c = Camera::FromFov(640, 480, 90.0);
  EXPECT_NEAR(c.fx, 320.0, 1e-9);
  EXPECT_NEAR(c.cx, 319.5, 1e-12);
  const Eigen::Vector2d right_edge = *c.ImgFromCam(Eigen::Vector3d(1.0, 0.0, 1.0));
  EXPECT_NEAR(right_edge.x(), 639.5, 1e-9);  // 45 deg lands on the outer pixel edge
}

TEST(Camera, FocalScaleIsOneAtTheReferenceCameraAndFollowsTheFocalLength) {
  EXPECT_EQ(FocalScale(Camera::FromFov(640, 480, 78.0)),
            1.0);  // exactly: defaults unchanged
  EXPECT_EQ(FocalScale(Camera::FromFov(1280, 960, 78.0)), 2.0);
  EXPECT_EQ(FocalScale(Camera::FromFov(800, 600, 78.0)), 1.25);
  // A narrower lens at the same width magnifies angles: larger radii.
  EXPECT_GT(FocalScale(Camera::FromFov(640, 480, 60.0)), 1.3);
  EXPECT_EQ(FocalScale(Camera::FromFov(320, 240, 78.0)), 0.5);
  // Search radii grow with the focal length and never shrink below the reference.
  EXPECT_EQ(SearchRadiusScale(Camera::FromFov(1280, 960, 78.0)), 2.0);
  EXPECT_EQ(SearchRadiusScale(Camera::FromFov(320, 240, 78.0)), 1.0);
}

TEST(Camera, ProjectUnprojectRoundTripWithDistortion) {
  const Camera c = DistortedCamera();
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d pixel(rng.Uniform(0, 639), rng.Uniform(0, 479));
    const Eigen::Vector3d ray = c.CamFromImg(pixel);
    const Eigen::Vector2d back = *c.ImgFromCam(ray * rng.Uniform(0.5, 50.0));
    EXPECT_NEAR((back - pixel).norm(), 0.0, 1e-8) << pixel.transpose();
  }
}

TEST(Camera, MatchesOpenCvDistortionFormula) {
  const Camera c = DistortedCamera();
  const double x = 0.3, y = -0.2;
  const double r2 = x * x + y * y;
  const double radial = 1 + c.k1 * r2 + c.k2 * r2 * r2 + c.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
  const Eigen::Vector2d d = c.Distort({x, y});
  EXPECT_DOUBLE_EQ(d.x(), xd);
  EXPECT_DOUBLE_EQ(d.y(), yd);
}

TEST(Camera, BehindCameraDoesNotProject) {
  EXPECT_FALSE(DistortedCamera().ImgFromCam(Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(Camera, ScaledKeepsTheSameRays) {
  const Camera c = DistortedCamera();
  const Camera half = c.Scaled(0.5);
  EXPECT_EQ(half.width, 320);
  const Eigen::Vector3d ray(0.1, -0.05, 1.0);
  const Eigen::Vector2d full = *c.ImgFromCam(ray);
  const Eigen::Vector2d small = *half.ImgFromCam(ray);
  EXPECT_NEAR((full.x() + 0.5) * 0.5 - 0.5, small.x(), 1e-9);
  EXPECT_NEAR((full.y() + 0.5) * 0.5 - 0.5, small.y(), 1e-9);
}

TEST(Camera, CheckRejectsBadIntrinsics) {
  Camera c;
  EXPECT_TRUE(c.Check());
  c.fx = -1;
  EXPECT_FALSE(c.Check());
}

}  // namespace
}  // namespace ptisim::slam
