#include "slam/core/transform.h"

#include <cmath>

#include "slam/core/angles.h"
#include "slam/core/check.h"

namespace ptisim::slam {

Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double alpha) {
  return Rigid3d(a.rotation.slerp(alpha, b.rotation),
                 (1.0 - alpha) * a.translation + alpha * b.translation);
}

Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
               const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();  // optical axis
  Eigen::Vector3d x = z.cross(up);                        // image right
  PTISIM_CHECK(x.norm() > 1e-9) << "LookAt: view direction parallel to up";
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Matrix3d world_from_cam_rotation;
  world_from_cam_rotation << x, y, z;
  return Rigid3d(world_from_cam_rotation, eye);
}

Rigid3d FromYawPitchRoll(const Eigen::Vector3d& position, double yaw_deg,
                         double pitch_deg, double roll_deg) {
  // Body frame (x forward, y left, z up) from ENU by yaw about z, then pitch
  // about the body's left axis (nose up positive), then roll about forward.
  const Eigen::Matrix3d world_from_body =
      (Eigen::AngleAxisd(yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(-pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  // OpenCV camera axes in body axes: x_cam = -y_body, y_cam = -z_body,
  // z_cam = x_body.
  Eigen::Matrix3d body_from_cam;
  body_from_cam << 0, 0, 1,  //
      -1, 0, 0,              //
      0, -1, 0;
  return Rigid3d(world_from_body * body_from_cam, position);
}

}  // namespace ptisim::slam
