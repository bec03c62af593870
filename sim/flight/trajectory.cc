#include "sim/flight/trajectory.h"

#include <algorithm>
#include <cmath>

#include "slam/core/check.h"

namespace ptisim::sim {

bool CameraTiming::Check() const {
  return rate_hz > 0.0 && rate_hz <= 1000.0 && exposure_s >= 0.0 &&
         exposure_s < 1.0 / rate_hz;
}

Trajectory::Trajectory(std::string kind, std::shared_ptr<const PlannedMotion> motion,
                       Perturbations perturbations, CameraTiming camera,
                       std::vector<Checkpoint> checkpoints)
    : kind_(std::move(kind)),
      motion_(std::move(motion)),
      perturbations_(std::move(perturbations)),
      camera_(camera),
      checkpoints_(std::move(checkpoints)) {
  PTISIM_CHECK(motion_ != nullptr);
  PTISIM_CHECK(camera_.Check());
}

MotionState Trajectory::Evaluate(double t_s) const {
  const double duration = duration_s();
  PTISIM_CHECK(t_s >= -1e-9 && t_s <= duration + 1e-9)
      << "t = " << t_s << " s outside [0, " << duration << "]";
  const double t = std::clamp(t_s, 0.0, duration);
  const PlannedState planned = motion_->At(t);

  MotionState out;
  out.t_s = t;
  Eigen::Vector3d dp, dv, da;
  perturbations_.PositionOffset(t, &dp, &dv, &da);
  out.velocity_mps = planned.velocity + dv;
  out.acceleration_mps2 = planned.acceleration + da;

  // Bursts add to yaw (about world +z) and pitch; jitter turns the camera
  // about its own axes afterwards.
  Attitude attitude = planned.attitude;
  Scalar2 yaw_offset, pitch_offset;
  perturbations_.AttitudeOffset(t, &yaw_offset, &pitch_offset);
  attitude.yaw = attitude.yaw + yaw_offset;
  attitude.pitch = attitude.pitch + pitch_offset;
  RotationChain chain;
  AppendAttitude(attitude, &chain);
  Scalar2 jitter[3];
  perturbations_.CameraJitter(t, jitter);
  chain.Rotate(Eigen::Vector3d::UnitX(), jitter[0]);
  chain.Rotate(Eigen::Vector3d::UnitY(), jitter[1]);
  chain.Rotate(Eigen::Vector3d::UnitZ(), jitter[2]);

  out.world_from_cam = slam::Rigid3d(chain.rotation(), planned.position + dp);
  out.angular_velocity_radps = chain.angular_velocity();
  return out;
}

MotionState Trajectory::EvaluateNs(slam::TimestampNs t_ns) const {
  return Evaluate(slam::NsToSeconds(t_ns));
}

int Trajectory::FrameCount() const {
  const double usable = duration_s() - 0.5 * camera_.exposure_s;
  if (usable < 0.0) return 0;
  // Integer nanoseconds decide, so FrameTimestampNs(k) + exposure/2 <= end.
  const slam::TimestampNs end_ns = slam::SecondsToNs(usable);
  int n = static_cast<int>(std::floor(usable * camera_.rate_hz)) + 1;
  while (n > 0 && FrameTimestampNs(n - 1) > end_ns) --n;
  while (FrameTimestampNs(n) <= end_ns) ++n;
  return n;
}

slam::TimestampNs Trajectory::FrameTimestampNs(int k) const {
  return static_cast<slam::TimestampNs>(
      std::llround(static_cast<double>(k) * 1e9 / camera_.rate_hz));
}

std::vector<slam::TimestampNs> Trajectory::FrameTimestamps() const {
  std::vector<slam::TimestampNs> out(FrameCount());
  for (int k = 0; k < static_cast<int>(out.size()); ++k) out[k] = FrameTimestampNs(k);
  return out;
}

FramePoses Trajectory::Frame(int k) const {
  PTISIM_CHECK(k >= 0 && k < FrameCount()) << "frame " << k;
  FramePoses f;
  f.t_ns = FrameTimestampNs(k);
  f.shutter_close_ns = f.t_ns + slam::SecondsToNs(0.5 * camera_.exposure_s);
  f.world_from_cam = EvaluateNs(f.t_ns).world_from_cam;
  const double close_s = std::min(slam::NsToSeconds(f.shutter_close_ns), duration_s());
  f.world_from_cam_shutter_close = Evaluate(close_s).world_from_cam;
  return f;
}

}  // namespace ptisim::sim
