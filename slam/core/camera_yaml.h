#pragma once
// Camera settings files of the sequence layouts: the ORB-SLAM2/3 settings
// YAML (camera.yaml) and EuRoC's cam0/sensor.yaml. The readers accept only
// the model PTI-SLAM implements, a pinhole camera with OpenCV's
// radial-tangential distortion, and throw InputError naming file, line and
// field for anything else (a fisheye model, a size beyond kMaxCameraSidePx).

#include <string>

#include "slam/core/camera.h"
#include "slam/core/image_io.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// Largest image width or height a settings file may give, pixels: what the
// image reader decodes.
constexpr int kMaxCameraSidePx = kMaxImageSidePx;

// Writes camera intrinsics in the ORB-SLAM2/3 settings layout ("%YAML:1.0",
// Camera.fx ...), readable by their mono_tum / mono_euroc examples.
void WriteOrbSlamCameraYaml(const std::string& path, const Camera& camera, double fps);
// Reads the ORB-SLAM2/3 settings layout (Camera.fx ... or Camera1.fx ...).
// Width and height come from Camera.width/height when present, else 2 c + 1.
// Camera.type, when given, must be "PinHole".
Camera ReadOrbSlamCameraYaml(const std::string& path, double* fps = nullptr);
// Writes EuRoC's cam0/sensor.yaml (pinhole, radial-tangential, T_BS identity).
void WriteEurocSensorYaml(const std::string& path, const Camera& camera, double fps);
// Reads EuRoC's cam0/sensor.yaml (intrinsics, distortion_coefficients,
// resolution, rate_hz); camera_model and distortion_model, when given, must
// be pinhole and radial-tangential (or Kalibr's radtan).
Camera ReadEurocSensorYaml(const std::string& path, double* fps = nullptr);
// EuRoC's T_BS in cam0/sensor.yaml, body_from_cam (EuRoC's ground truth is
// the body's pose); identity when the file has none.
Rigid3d ReadEurocBodyFromCam(const std::string& path);

}  // namespace ptisim::slam
