#pragma once
// Rigid and similarity transforms. A transform is named after what it maps:
// `world_from_cam * p_cam` gives the point in world coordinates.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ptisim::slam {

// A rotation followed by a translation: x' = R x + t.
struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         // metres

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : rotation(r.normalized()), translation(t) {}
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  // Inverse transform (a_from_b -> b_from_a).
  Rigid3d Inverse() const {
    const Eigen::Quaterniond r_inv = rotation.conjugate();
    return Rigid3d(r_inv, -(r_inv * translation));
  }
  // 3x4 matrix [R | t].
  Eigen::Matrix<double, 3, 4> ToMatrix3x4() const {
    Eigen::Matrix<double, 3, 4> m;
    m.leftCols<3>() = rotation.toRotationMatrix();
    m.col(3) = translation;
    return m;
  }
  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
};

inline Eigen::Vector3d operator*(const Rigid3d& a_from_b, const Eigen::Vector3d& p_b) {
  return a_from_b.rotation * p_b + a_from_b.translation;
}
inline Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  return Rigid3d(a_from_b.rotation * b_from_c.rotation,
                 a_from_b.rotation * b_from_c.translation + a_from_b.translation);
}

// A similarity: x' = s R x + t. Monocular SLAM maps relate to the world by one.
struct Sim3d {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Sim3d() = default;
  Sim3d(double s, const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : scale(s), rotation(r.normalized()), translation(t) {}

  Sim3d Inverse() const {
    const Eigen::Quaterniond r_inv = rotation.conjugate();
    return Sim3d(1.0 / scale, r_inv, -(r_inv * translation) / scale);
  }
  Eigen::Matrix4d ToMatrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = scale * rotation.toRotationMatrix();
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
};

inline Eigen::Vector3d operator*(const Sim3d& a_from_b, const Eigen::Vector3d& p_b) {
  return a_from_b.scale * (a_from_b.rotation * p_b) + a_from_b.translation;
}
inline Sim3d operator*(const Sim3d& a_from_b, const Sim3d& b_from_c) {
  return Sim3d(a_from_b.scale * b_from_c.scale, a_from_b.rotation * b_from_c.rotation,
               a_from_b * b_from_c.translation);
}

// Spherical interpolation of rotation and linear of translation, alpha in [0, 1].
Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double alpha);

// Rotation of a camera (OpenCV axes: x right, y down, z forward) at `eye`
// looking at `target`, with world `up` (ENU: +z) kept upward in the image.
// Returns world_from_cam. `up` must not be parallel to the viewing direction.
Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
               const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// world_from_cam for a camera at `position` with yaw (from east, counter-
// clockwise, about +z), pitch (positive looks up) and roll (about the optical
// axis, clockwise in the image), all in degrees. Yaw 0, pitch 0 looks east.
Rigid3d FromYawPitchRoll(const Eigen::Vector3d& position, double yaw_deg,
                         double pitch_deg, double roll_deg);

}  // namespace ptisim::slam
