#pragma once
// Internal to slam_optim: Ceres reprojection residuals of an undistorted
// pinhole camera, with analytic Jacobians on Ceres' Eigen-quaternion
// parametrisation (a camera block holds the quaternion coefficients x y z w,
// on ceres::EigenQuaternionManifold, then the translation). Includes Ceres: include only
// from .cc files and tests, never from a public header.
//
// Residual = sqrt(inv_sigma2) * (pi(R X + t) - pixel), so its squared norm is
// the chi2 that ORB-SLAM thresholds (whitened units).

#include <cmath>

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <ceres/sized_cost_function.h>
#include <ceres/sphere_manifold.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam::internal {

// Depth (m) below which a point counts as behind the camera.
constexpr double kMinDepthM = 1e-6;

// The four pinhole intrinsics (pixels); distortion is ignored on purpose.
struct Pinhole {
  double fx, fy, cx, cy;
  explicit Pinhole(const Camera& c) : fx(c.fx), fy(c.fy), cx(c.cx), cy(c.cy) {}

  // Pixel of a camera-frame point (no depth check).
  template <typename T>
  Eigen::Matrix<T, 2, 1> Project(const Eigen::Matrix<T, 3, 1>& p_cam) const {
    return Eigen::Matrix<T, 2, 1>(T(fx) * p_cam.x() / p_cam.z() + T(cx),
                                  T(fy) * p_cam.y() / p_cam.z() + T(cy));
  }
};

// Whitened squared reprojection error (chi2) of a camera-frame point; returns
// false (and leaves chi2 alone) when the point is behind the camera.
inline bool ReprojectionChi2(const Pinhole& pinhole, const Eigen::Vector3d& p_cam,
                             const Eigen::Vector2d& pixel, double inv_sigma2,
                             double* chi2) {
  if (p_cam.z() < kMinDepthM) return false;
  *chi2 = inv_sigma2 * (pinhole.Project(p_cam) - pixel).squaredNorm();
  return true;
}

// d(R(q) x)/d(qx, qy, qz, qw) for a unit quaternion q = (v, w). From
// R(q) x = x + 2 w (v cross x) + 2 v cross (v cross x), which holds on the unit
// sphere; only derivatives along the sphere (the manifold's tangent) matter.
inline Eigen::Matrix<double, 3, 4> RotatedPointJacobian(const Eigen::Quaterniond& q,
                                                        const Eigen::Vector3d& x) {
  const Eigen::Vector3d v = q.vec();
  const double w = q.w();
  Eigen::Matrix3d x_hat;
  x_hat << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  Eigen::Matrix<double, 3, 4> j;
  j.leftCols<3>() = -2.0 * w * x_hat +
                    2.0 * (v * x.transpose() + v.dot(x) * Eigen::Matrix3d::Identity() -
                           2.0 * x * v.transpose());
  j.col(3) = 2.0 * v.cross(x);
  return j;
}

// A camera pose cam_from_world as one Ceres parameter block: quaternion
// coefficients (x y z w) then translation (m), on PoseManifold.
using PoseBlock = Eigen::Matrix<double, 7, 1>;
// Quaternion manifold on the first four, Euclidean on the last three (one block
// per camera: Ceres' Schur eliminator then uses its 2x3x6 specialisation,
// measured 20% faster than separate rotation and translation blocks).
using PoseManifold =
    ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;
// The same with the translation on its sphere: the norm is held (a scale anchor).
using ScaleAnchorManifold =
    ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::SphereManifold<3>>;

// The block of a pose (quaternion normalised).
inline PoseBlock ToPoseBlock(const Rigid3d& cam_from_world) {
  PoseBlock block;
  block << cam_from_world.rotation.normalized().coeffs(), cam_from_world.translation;
  return block;
}

// The pose of a block (quaternion normalised).
inline Rigid3d FromPoseBlock(const PoseBlock& block) {
  return Rigid3d(Eigen::Quaterniond(block.head<4>()), block.tail<3>());
}

// Whitened residual of a camera-frame point and, if d_p is not null, its
// derivative with respect to the point (2x3). False when behind the camera.
inline bool WhitenedResidual(const Pinhole& pinhole, const Eigen::Vector2d& pixel,
                             double sqrt_info, const Eigen::Vector3d& p, double* residual,
                             Eigen::Matrix<double, 2, 3>* d_p) {
  if (p.z() < kMinDepthM) return false;
  const double inv_z = 1.0 / p.z();
  residual[0] = sqrt_info * (pinhole.fx * p.x() * inv_z + pinhole.cx - pixel.x());
  residual[1] = sqrt_info * (pinhole.fy * p.y() * inv_z + pinhole.cy - pixel.y());
  if (d_p != nullptr) {
    *d_p << pinhole.fx * inv_z, 0.0, -pinhole.fx * p.x() * inv_z * inv_z,  //
        0.0, pinhole.fy * inv_z, -pinhole.fy * p.y() * inv_z * inv_z;
    *d_p *= sqrt_info;
  }
  return true;
}

// Evaluates point x_world seen by the camera `pose` (a PoseBlock): residual,
// and the 2x7 row-major Jacobian for the pose and 2x3 for the point when
// those pointers are not null.
inline bool EvaluateReprojection(const Pinhole& pinhole, const Eigen::Vector2d& pixel,
                                 double sqrt_info, const double* pose,
                                 const double* x_world, double* residual, double* d_pose,
                                 double* d_x) {
  const Eigen::Map<const Eigen::Quaterniond> q(pose);
  const Eigen::Map<const Eigen::Vector3d> t(pose + 4);
  const Eigen::Map<const Eigen::Vector3d> x(x_world);
  Eigen::Matrix<double, 2, 3> d_p;
  const bool jacobians = d_pose != nullptr || d_x != nullptr;
  if (!WhitenedResidual(pinhole, pixel, sqrt_info, q * x + t, residual,
                        jacobians ? &d_p : nullptr)) {
    return false;
  }
  if (d_pose != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> jacobian(d_pose);
    jacobian.leftCols<4>() = d_p * RotatedPointJacobian(q, x);
    jacobian.rightCols<3>() = d_p;
  }
  if (d_x != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> jacobian(d_x);
    jacobian = d_p * q.toRotationMatrix();
  }
  return true;
}

// Motion-only residual: one PoseBlock parameter, the point fixed. While
// `*active` is false (an outlier this round) it contributes nothing.
class PoseReprojectionCost final : public ceres::SizedCostFunction<2, 7> {
 public:
  PoseReprojectionCost(const Pinhole& pinhole, const Eigen::Vector3d& point_world,
                       const Eigen::Vector2d& pixel, double inv_sigma2,
                       const unsigned char* active)
      : pinhole_(pinhole),
        point_world_(point_world),
        pixel_(pixel),
        sqrt_info_(std::sqrt(inv_sigma2)),
        active_(active) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double* d_pose = jacobians != nullptr ? jacobians[0] : nullptr;
    if (!*active_) {
      residuals[0] = residuals[1] = 0.0;
      if (d_pose != nullptr) Eigen::Map<Eigen::Matrix<double, 14, 1>>(d_pose).setZero();
      return true;
    }
    return EvaluateReprojection(pinhole_, pixel_, sqrt_info_, parameters[0],
                                point_world_.data(), residuals, d_pose, nullptr);
  }

 private:
  Pinhole pinhole_;
  Eigen::Vector3d point_world_;
  Eigen::Vector2d pixel_;
  double sqrt_info_;
  const unsigned char* active_;
};

// Bundle-adjustment residual: parameters PoseBlock (7) and point (3).
class BaReprojectionCost final : public ceres::SizedCostFunction<2, 7, 3> {
 public:
  BaReprojectionCost(const Pinhole& pinhole, const Eigen::Vector2d& pixel,
                     double inv_sigma2)
      : pinhole_(pinhole), pixel_(pixel), sqrt_info_(std::sqrt(inv_sigma2)) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return EvaluateReprojection(pinhole_, pixel_, sqrt_info_, parameters[0],
                                parameters[1], residuals,
                                jacobians != nullptr ? jacobians[0] : nullptr,
                                jacobians != nullptr ? jacobians[1] : nullptr);
  }

 private:
  Pinhole pinhole_;
  Eigen::Vector2d pixel_;
  double sqrt_info_;
};

// The same residual as a templated functor (ceres::AutoDiffCostFunction with
// blocks 7, 3): the reference the analytic Jacobians are tested against
// (autodiff measured 1.5-2x slower than the analytic form).
struct ReprojectionFunctor {
  Pinhole pinhole;
  Eigen::Vector2d pixel;
  double sqrt_info;

  template <typename T>
  bool operator()(const T* pose, const T* x_world, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose);
    const Eigen::Matrix<T, 3, 1> p =
        q * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(x_world) +
        Eigen::Map<const Eigen::Matrix<T, 3, 1>>(pose + 4);
    const Eigen::Matrix<T, 2, 1> uv = pinhole.Project(p);
    residual[0] = T(sqrt_info) * (uv.x() - T(pixel.x()));
    residual[1] = T(sqrt_info) * (uv.y() - T(pixel.y()));
    return true;
  }
};

}  // namespace ptisim::slam::internal
