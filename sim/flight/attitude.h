#pragma once
// Camera orientation as smooth functions of time with exact angular
// velocity. Orientation is built as a chain of elementary rotations, each
// about a fixed axis by an angle that varies smoothly in time; the angular
// velocity of the product follows exactly from the chain rule
//   R = R1 R2 ... Rn,  omega_world = sum_k (R1 ... R(k-1)) axis_k dtheta_k/dt.

#include <Eigen/Core>

#include "sim/flight/profiles.h"

namespace ptisim::sim {

// Yaw (about world +z, from east, counter-clockwise), pitch (positive looks
// up) and roll (about the optical axis, clockwise in the image), radians, as
// slam::FromYawPitchRoll defines them. Only the value and the first
// derivative (rad/s) of each are used.
struct Attitude {
  Scalar2 yaw;
  Scalar2 pitch;
  Scalar2 roll;
};

// A product of rotations with its angular velocity.
class RotationChain {
 public:
  // Right-multiplies by a rotation of angle.v radians about `axis` (unit,
  // expressed in the frame the chain has reached), turning at angle.d1 rad/s.
  void Rotate(const Eigen::Vector3d& axis, const Scalar2& angle);
  // Right-multiplies by a constant rotation.
  void Multiply(const Eigen::Matrix3d& r);

  // The product so far (maps the last frame into the first, the world).
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  // Angular velocity of the product, rad/s, in the first (world) frame:
  // d/dt rotation() = [omega]x rotation().
  const Eigen::Vector3d& angular_velocity() const { return omega_; }

 private:
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();
};

// Appends the world_from_cam rotation of `a` to `chain` (yaw about +z, pitch
// about the body's left axis, roll about forward, then OpenCV camera axes),
// exactly as slam::FromYawPitchRoll builds it.
void AppendAttitude(const Attitude& a, RotationChain* chain);

// Yaw and pitch (roll 0) of a camera at `eye` moving with `eye_velocity`
// (m/s) that keeps a fixed `target` on its optical axis; rates are exact.
// Equal to slam::LookAt(eye, target) with up = +z. The camera must not be
// straight above or below the target.
Attitude LookAtAttitude(const Eigen::Vector3d& eye, const Eigen::Vector3d& eye_velocity,
                        const Eigen::Vector3d& target);

// Wraps an angle to (-pi, pi].
double WrapAngle(double rad);

}  // namespace ptisim::sim
