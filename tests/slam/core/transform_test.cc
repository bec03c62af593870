#include "slam/core/transform.h"

#include <gtest/gtest.h>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

TEST(Rigid3d, InverseComposesToIdentity) {
  const Rigid3d a(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(1, -2, 0.5));
  const Rigid3d id = a * a.Inverse();
  EXPECT_NEAR(id.translation.norm(), 0.0, 1e-12);
  EXPECT_NEAR(id.rotation.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}

TEST(Sim3d, InverseAndComposition) {
  const Sim3d s(2.5,
                Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitY())),
                Eigen::Vector3d(0.3, 4, -1));
  const Eigen::Vector3d p(1, 2, 3);
  EXPECT_NEAR((s.Inverse() * (s * p) - p).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((s * s) * p - s * (s * p)).norm(), 0.0, 1e-12);
}

TEST(LookAt, OpticalAxisPointsAtTargetWithUpUpward) {
  const Eigen::Vector3d eye(3, 0, 1), target(0, 0, 1.5);
  const Rigid3d world_from_cam = LookAt(eye, target);
  const Eigen::Vector3d forward = world_from_cam.RotationMatrix().col(2);
  EXPECT_NEAR((forward - (target - eye).normalized()).norm(), 0.0, 1e-12);
  // Image "down" (cam +y) has a negative world z component.
  EXPECT_LT(world_from_cam.RotationMatrix().col(1).z(), 0.0);
  // The target projects to the optical axis.
  const Eigen::Vector3d in_cam = world_from_cam.Inverse() * target;
  EXPECT_NEAR(in_cam.x(), 0.0, 1e-12);
  EXPECT_NEAR(in_cam.y(), 0.0, 1e-12);
}

TEST(FromYawPitchRoll, ZeroLooksEastPositivePitchLooksUp) {
  const Rigid3d east = FromYawPitchRoll(Eigen::Vector3d::Zero(), 0, 0, 0);
  EXPECT_NEAR((east.RotationMatrix().col(2) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  const Rigid3d north = FromYawPitchRoll(Eigen::Vector3d::Zero(), 90, 0, 0);
  EXPECT_NEAR((north.RotationMatrix().col(2) - Eigen::Vector3d::UnitY()).norm(), 0,
              1e-12);
  const Rigid3d up = FromYawPitchRoll(Eigen::Vector3d::Zero(), 0, 30, 0);
  EXPECT_GT(up.RotationMatrix().col(2).z(), 0.49);
}

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    (void)c;
  }
  EXPECT_NE(Rng(42).Uniform(), Rng(43).Uniform());
  EXPECT_EQ(HashUniform(1, 2, 3, 4), HashUniform(1, 2, 3, 4));
}

}  // namespace
}  // namespace ptisim::slam
