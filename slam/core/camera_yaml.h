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

// ORB-SLAM's feature extractor settings (ORBextractor.*), which its settings
// parsers require beside the camera. OrbSlamSettingsOf (orb_extractor.h) gives
// the ones of PTI-SLAM's extractor.
struct OrbSlamExtractorSettings {
  int features = 0;           // ORBextractor.nFeatures
  double scale_factor = 0.0;  // ORBextractor.scaleFactor
  int levels = 0;             // ORBextractor.nLevels
  int ini_fast = 0;           // ORBextractor.iniThFAST
  int min_fast = 0;           // ORBextractor.minThFAST
};

// Writes the settings file in the layout that ORB-SLAM2 and ORB-SLAM3 (which
// takes it when File.version is absent) both read: "%YAML:1.0", Camera.type,
// Camera.fx ... Camera.k3 always written as reals (their parsers test
// isReal(), and "0" is an integer), Camera.width/height/fps/RGB, the
// ORBextractor keys and the Viewer keys, which they read even with the viewer
// off. Our readers take it too (ReadOrbSlamCameraYaml).
void WriteOrbSlamCameraYaml(const std::string& path, const Camera& camera, double fps,
                            const OrbSlamExtractorSettings& orb);
// ORB-SLAM3's IMU settings (IMU.*), for its monocular-inertial examples:
// continuous-time densities as Kalibr gives them.
struct OrbSlamImuSettings {
  double noise_gyro = 0.0;  // IMU.NoiseGyro, rad/s/sqrt(Hz)
  double noise_acc = 0.0;   // IMU.NoiseAcc, m/s^2/sqrt(Hz)
  double gyro_walk = 0.0;   // IMU.GyroWalk, rad/s^2/sqrt(Hz)
  double acc_walk = 0.0;    // IMU.AccWalk, m/s^3/sqrt(Hz)
  double frequency = 0.0;   // IMU.Frequency, Hz
  Rigid3d imu_from_cam;     // IMU.T_b_c1 (the body is the IMU)
};

// Writes the same settings in ORB-SLAM3's v1.0 layout (File.version "1.0",
// Camera1.fx ..., an integer Camera.fps: the rate rounded, at least 1), with
// the IMU.* keys when `imu` is given.
void WriteOrbSlam3CameraYaml(const std::string& path, const Camera& camera, double fps,
                             const OrbSlamExtractorSettings& orb,
                             const OrbSlamImuSettings* imu = nullptr);
// Reads the ORB-SLAM2/3 settings layout (Camera.fx ..., or ORB-SLAM3 v1.0's
// Camera1.fx ...). Width and height come from Camera.width/height when
// present, else 2 c + 1; the rate from Camera.fps.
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
