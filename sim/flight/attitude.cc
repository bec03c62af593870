#include "sim/flight/attitude.h"

#include <cmath>

#include <Eigen/Geometry>

#include "slam/core/check.h"

namespace ptisim::sim {

void RotationChain::Rotate(const Eigen::Vector3d& axis, const Scalar2& angle) {
  omega_ += rotation_ * (axis * angle.d1);
  rotation_ = rotation_ * Eigen::AngleAxisd(angle.v, axis).toRotationMatrix();
}

void RotationChain::Multiply(const Eigen::Matrix3d& r) { rotation_ = rotation_ * r; }

void AppendAttitude(const Attitude& a, RotationChain* chain) {
  // Same factors as slam::FromYawPitchRoll (slam/core/transform.cc).
  chain->Rotate(Eigen::Vector3d::UnitZ(), a.yaw);
  chain->Rotate(Eigen::Vector3d::UnitY(), a.pitch * -1.0);
  chain->Rotate(Eigen::Vector3d::UnitX(), a.roll);
  Eigen::Matrix3d body_from_cam;
  body_from_cam << 0, 0, 1,  //
      -1, 0, 0,              //
      0, -1, 0;
  chain->Multiply(body_from_cam);
}

Attitude LookAtAttitude(const Eigen::Vector3d& eye, const Eigen::Vector3d& eye_velocity,
                        const Eigen::Vector3d& target) {
  const Eigen::Vector3d d = target - eye;
  const Eigen::Vector3d dd = -eye_velocity;  // the target is fixed
  const double rho2 = d.x() * d.x() + d.y() * d.y();
  PTISIM_CHECK(rho2 > 1e-12) << "LookAtAttitude: camera straight above or below target";
  const double rho = std::sqrt(rho2);
  const double drho = (d.x() * dd.x() + d.y() * dd.y()) / rho;
  Attitude a;
  a.yaw.v = std::atan2(d.y(), d.x());
  a.yaw.d1 = (d.x() * dd.y() - d.y() * dd.x()) / rho2;
  a.pitch.v = std::atan2(d.z(), rho);
  a.pitch.d1 = (rho * dd.z() - d.z() * drho) / (rho2 + d.z() * d.z());
  return a;
}

double WrapAngle(double rad) {
  double r = std::remainder(rad, 2.0 * M_PI);  // in [-pi, pi]
  if (r <= -M_PI) r += 2.0 * M_PI;
  return r;
}

}  // namespace ptisim::sim
