#include "slam/optim/reprojection_cost.h"

#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include "slam/core/random.h"

namespace ptisim::slam::internal {
namespace {

TEST(BaReprojectionCost, AnalyticJacobiansMatchAutodiff) {
  const Pinhole pinhole(Camera::FromFov(640, 480, 70.0));
  Rng rng(1);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(
        rng.Uniform(0, 3),
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized()));
    const Eigen::Vector3d t(rng.Normal(), rng.Normal(), rng.Normal());
    // A point 2-10 m in front of the camera.
    const Eigen::Vector3d p_cam(rng.Uniform(-2, 2), rng.Uniform(-2, 2),
                                rng.Uniform(2, 10));
    const Eigen::Vector3d x = q.conjugate() * (p_cam - t);
    const Eigen::Vector2d pixel(rng.Uniform(0, 640), rng.Uniform(0, 480));
    const double inv_sigma2 = 1.0 / std::pow(1.2, 2 * (k % 8));

    const BaReprojectionCost analytic(pinhole, pixel, inv_sigma2);
    const ceres::AutoDiffCostFunction<ReprojectionFunctor, 2, 7, 3> autodiff(
        new ReprojectionFunctor{pinhole, pixel, std::sqrt(inv_sigma2)});
    const PoseBlock pose = ToPoseBlock(Rigid3d(q, t));
    const double* parameters[] = {pose.data(), x.data()};
    double r_a[2], r_b[2];
    Eigen::Matrix<double, 2, 7, Eigen::RowMajor> dpose_a, dpose_b;
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor> dx_a, dx_b;
    double* jac_a[] = {dpose_a.data(), dx_a.data()};
    double* jac_b[] = {dpose_b.data(), dx_b.data()};
    ASSERT_TRUE(analytic.Evaluate(parameters, r_a, jac_a));
    ASSERT_TRUE(autodiff.Evaluate(parameters, r_b, jac_b));
    EXPECT_NEAR(r_a[0], r_b[0], 1e-9);
    EXPECT_NEAR(r_a[1], r_b[1], 1e-9);
    const double scale = 1.0 + dpose_b.norm();
    EXPECT_LT((dpose_a - dpose_b).norm(), 1e-10 * scale);
    EXPECT_LT((dx_a - dx_b).norm(), 1e-10 * scale);
    // The motion-only cost gives the same residual and pose Jacobian.
    const unsigned char active = 1;
    const PoseReprojectionCost pose_only(pinhole, x, pixel, inv_sigma2, &active);
    const double* pose_parameters[] = {pose.data()};
    double r_c[2];
    Eigen::Matrix<double, 2, 7, Eigen::RowMajor> dpose_c;
    double* jac_c[] = {dpose_c.data()};
    ASSERT_TRUE(pose_only.Evaluate(pose_parameters, r_c, jac_c));
    EXPECT_EQ(r_c[0], r_a[0]);
    EXPECT_EQ((dpose_c - dpose_a).norm(), 0.0);
  }
}

TEST(BaReprojectionCost, FailsBehindTheCamera) {
  const Pinhole pinhole(Camera::FromFov(640, 480, 70.0));
  const BaReprojectionCost cost(pinhole, Eigen::Vector2d(320, 240), 1.0);
  const PoseBlock pose = ToPoseBlock(Rigid3d());
  const Eigen::Vector3d x(0.1, 0.2, -3.0);
  const double* parameters[] = {pose.data(), x.data()};
  double r[2];
  EXPECT_FALSE(cost.Evaluate(parameters, r, nullptr));
}

TEST(PoseReprojectionCost, InactiveObservationContributesNothing) {
  const Pinhole pinhole(Camera::FromFov(640, 480, 70.0));
  unsigned char active = 1;
  const PoseReprojectionCost cost(pinhole, Eigen::Vector3d(0.5, 0.2, 4.0),
                                  Eigen::Vector2d(100, 100), 1.0, &active);
  const PoseBlock pose = ToPoseBlock(Rigid3d());
  const double* parameters[] = {pose.data()};
  double r[2];
  Eigen::Matrix<double, 2, 7, Eigen::RowMajor> dpose;
  double* jacobians[] = {dpose.data()};
  ASSERT_TRUE(cost.Evaluate(parameters, r, jacobians));
  EXPECT_GT(std::hypot(r[0], r[1]), 10.0);
  active = 0;
  ASSERT_TRUE(cost.Evaluate(parameters, r, jacobians));
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 0.0);
  EXPECT_EQ(dpose.norm(), 0.0);
}

}  // namespace
}  // namespace ptisim::slam::internal
