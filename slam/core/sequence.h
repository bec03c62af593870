#pragma once
// Image sequences on disk, as SLAM reads them and the simulator writes them:
// TUM RGB-D layout (rgb.txt, groundtruth.txt) and EuRoC/ASL layout
// (mav0/cam0/data.csv), camera intrinsics in the ORB-SLAM2/3 settings YAML or
// EuRoC's sensor.yaml. Lives in slam/core so both sides share one definition
// of every format without slam/ linking sim/.

#include <optional>
#include <string>
#include <vector>

#include "slam/core/camera.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// A timestamped pose, world_from_cam.
struct StampedPose {
  TimestampNs t_ns = 0;
  Rigid3d world_from_cam;
};

// A timestamp as TUM files write it: seconds with 9 decimals, exact to the ns.
std::string FormatTumTimestamp(TimestampNs t_ns);
// A timestamp as TUM files write it: seconds with 9 decimals, exact to the ns.
std::string FormatTumTimestamp(TimestampNs t_ns);
// One TUM trajectory line: "t tx ty tz qx qy qz qw", t in seconds (9 decimals).
std::string FormatTumPose(const StampedPose& pose);
// Writes a TUM trajectory file (a '#' header line, then one line per pose),
// atomically. Throws InputError when the file cannot be written.
void WriteTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                        const std::string& header = "timestamp tx ty tz qx qy qz qw");
// Reads a TUM trajectory (comments '#', blank lines skipped; commas or
// spaces). Throws InputError naming file and line for malformed lines.
std::vector<StampedPose> ReadTumTrajectory(const std::string& path);

// Writes camera intrinsics in the ORB-SLAM2/3 settings layout ("%YAML:1.0",
// Camera.fx ...), readable by their mono_tum / mono_euroc examples.
void WriteOrbSlamCameraYaml(const std::string& path, const Camera& camera, double fps);
// Reads the ORB-SLAM2/3 settings layout (Camera.fx ... or Camera1.fx ...).
// Width and height come from Camera.width/height when present.
Camera ReadOrbSlamCameraYaml(const std::string& path, double* fps = nullptr);
// Writes EuRoC's cam0/sensor.yaml (pinhole, radial-tangential, T_BS identity).
void WriteEurocSensorYaml(const std::string& path, const Camera& camera, double fps);
// Reads EuRoC's cam0/sensor.yaml (intrinsics, distortion_coefficients,
// resolution, rate_hz).
Camera ReadEurocSensorYaml(const std::string& path, double* fps = nullptr);

// One frame of a sequence.
struct SequenceFrame {
  TimestampNs t_ns = 0;
  std::string image_path;         // absolute or relative to the working folder
  std::string segmentation_path;  // PTI-Sim's segmentation/<t_ns>.png, "" when none
};

// A sequence folder opened for reading.
struct Sequence {
  std::string root;    // the folder
  std::string layout;  // "tum" or "euroc"
  Camera camera;
  double fps = 0.0;  // from the settings file, or the frame spacing
  std::vector<SequenceFrame> frames;
  std::string groundtruth_path;  // "" when the sequence has none (never read by SLAM)
  std::string survey_path;       // PTI-Sim survey.csv, "" when absent
};

// Opens a TUM (rgb.txt) or EuRoC (mav0/cam0/data.csv) folder. Camera from
// camera.yaml (ORB-SLAM layout) in the root, else EuRoC's sensor.yaml, else
// `fallback_camera_yaml` when given. Throws InputError naming the file.
Sequence OpenSequence(const std::string& root,
                      const std::string& fallback_camera_yaml = "");

}  // namespace ptisim::slam
