#pragma once
// A camera trajectory: the exact camera state at any time of a flight, and
// the frame timestamps of the camera that records it. Poses are
// world_from_cam (world ENU metres, OpenCV camera axes: x right, y down,
// z forward).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/flight/attitude.h"
#include "sim/flight/perturbation.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::sim {

// The exact state of the camera at one instant.
struct MotionState {
  double t_s = 0.0;              // seconds from the start of the plan
  slam::Rigid3d world_from_cam;  // pose
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();       // d/dt position, world
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();  // d2/dt2 position, world
  // Angular velocity in the WORLD frame (ENU), rad/s:
  // d/dt R_world_from_cam = [angular_velocity_radps]x R_world_from_cam.
  // In camera axes it is R^T * angular_velocity_radps.
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
};

// The plan's own motion, before perturbations.
struct PlannedState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // world ENU, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
  Attitude attitude;                                       // rad, rad/s
};

// A flight plan's unperturbed motion (circumvolant, checkpoint, handheld).
class PlannedMotion {
 public:
  virtual ~PlannedMotion() = default;
  // Length of the plan, seconds.
  virtual double duration_s() const = 0;
  // State at t_s in [0, duration_s()].
  virtual PlannedState At(double t_s) const = 0;
};

// The camera that records the flight.
struct CameraTiming {
  double rate_hz = 20.0;      // frames per second
  double exposure_s = 0.005;  // shutter open time (motion blur), seconds, < 1 / rate_hz
  bool Check() const;         // ranges valid
};

// One frame's timing and poses for the renderer.
struct FramePoses {
  slam::TimestampNs t_ns = 0;              // frame timestamp = mid-exposure
  slam::TimestampNs shutter_close_ns = 0;  // t_ns + exposure / 2
  slam::Rigid3d world_from_cam;            // at mid-exposure
  slam::Rigid3d world_from_cam_shutter_close;
};

// A named stop of a checkpoint plan with its schedule (also via points the
// route planner inserted to keep clear of the tower).
struct Checkpoint {
  std::string name;                                    // e.g. "F_insulator_2"
  std::string target;                                  // what it examines ("" if none)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world ENU, m
  double yaw_deg = 0.0;       // heading, from east counter-clockwise, degrees
  double pitch_deg = 0.0;     // gimbal pitch, positive up, degrees
  double hover_s = 3.0;       // time spent still at the point, seconds
  bool via = false;           // a pass point inserted by the route planner
  double arrive_s = 0.0;      // filled by the plan: when the hover begins, s
  double leave_s = 0.0;       // when the hover ends, s
  slam::InputLocation where;  // where the plan file defines it (messages)
  // The point aimed at (world ENU, m) when the plan names one; pass points
  // inserted between two aimed points aim between their targets.
  std::optional<Eigen::Vector3d> look_at;
};

// The flown trajectory: a plan's motion with its perturbations, recorded by
// a camera. Cheap to copy (the plan's motion is shared, immutable).
class Trajectory {
 public:
  // `kind` names the plan type ("circumvolant", ...); `checkpoints` lists the
  // stops of checkpoint plans (empty for the others).
  Trajectory(std::string kind, std::shared_ptr<const PlannedMotion> motion,
             Perturbations perturbations, CameraTiming camera,
             std::vector<Checkpoint> checkpoints = {});

  // Exact state at t_s in [0, duration_s()] (checked).
  MotionState Evaluate(double t_s) const;
  // Same at a timestamp, nanoseconds from the start.
  MotionState EvaluateNs(slam::TimestampNs t_ns) const;
  // Pose only.
  slam::Rigid3d WorldFromCam(double t_s) const { return Evaluate(t_s).world_from_cam; }

  double duration_s() const { return motion_->duration_s(); }
  // Frames whose shutter closes within the plan: k / rate_hz + exposure / 2
  // <= duration_s(), k = 0, 1, ...
  int FrameCount() const;
  // Timestamp of frame k (mid-exposure), ns: round(k * 1e9 / rate_hz).
  slam::TimestampNs FrameTimestampNs(int k) const;
  // All frame timestamps, ns.
  std::vector<slam::TimestampNs> FrameTimestamps() const;
  // Timing and the two poses the renderer takes for frame k.
  FramePoses Frame(int k) const;

  const std::string& kind() const { return kind_; }
  const CameraTiming& camera() const { return camera_; }
  const Perturbations& perturbations() const { return perturbations_; }
  const std::vector<Checkpoint>& checkpoints() const { return checkpoints_; }

 private:
  std::string kind_;
  std::shared_ptr<const PlannedMotion> motion_;
  Perturbations perturbations_;
  CameraTiming camera_;
  std::vector<Checkpoint> checkpoints_;
};

}  // namespace ptisim::sim
