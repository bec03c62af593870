#pragma once
// Image sequences on disk, as SLAM reads them and the simulator writes them:
// TUM RGB-D layout (rgb.txt, groundtruth.txt) and EuRoC/ASL layout
// (mav0/cam0/data.csv, state_groundtruth_estimate0/data.csv), camera
// intrinsics in the ORB-SLAM2/3 settings YAML or EuRoC's sensor.yaml
// (camera_yaml.h). Lives in slam/core so both sides share one definition
// of every format without slam/ linking sim/.

#include <optional>
#include <string>
#include <vector>

#include "slam/core/camera.h"
#include "slam/core/camera_yaml.h"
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
// One TUM trajectory line: "t tx ty tz qx qy qz qw", t in seconds (9 decimals).
std::string FormatTumPose(const StampedPose& pose);
// Writes a TUM trajectory file (a '#' header line, then one line per pose),
// atomically. Throws InputError when the file cannot be written.
void WriteTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                        const std::string& header = "timestamp tx ty tz qx qy qz qw");
// Reads a TUM trajectory (comments '#', blank lines skipped; commas or
// spaces). Throws InputError naming file and line for malformed lines and
// timestamps outside int64 nanoseconds.
std::vector<StampedPose> ReadTumTrajectory(const std::string& path);
// Reads EuRoC's ground truth (state_groundtruth_estimate0/data.csv:
// "t_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z, ..." per line, comments '#') as
// world_from_cam = world_from_body * body_from_cam. Throws InputError naming
// file and line for malformed lines.
std::vector<StampedPose> ReadEurocGroundTruth(const std::string& path,
                                              const Rigid3d& body_from_cam = Rigid3d());

// One frame of a sequence.
struct SequenceFrame {
  TimestampNs t_ns = 0;
  std::string image_path;         // absolute or relative to the working folder
  std::string segmentation_path;  // PTI-Sim segmentation (segmentation.txt), "" when none
  int index_line = 0;             // 1-based line of the index file that lists it
};

// A sequence folder opened for reading.
struct Sequence {
  std::string root;        // the folder
  std::string layout;      // "tum" or "euroc"
  std::string index_path;  // rgb.txt or mav0/cam0/data.csv
  Camera camera;
  double fps = 0.0;  // from the settings file, or the frame spacing
  std::vector<SequenceFrame> frames;
  std::string groundtruth_path;  // "" when the sequence has none (never read by SLAM)
  Rigid3d body_from_cam;         // EuRoC's T_BS (cam0/sensor.yaml); else identity
  std::string survey_path;       // PTI-Sim survey.csv, "" when absent
  std::string gnss_path;         // PTI-Sim gnss.csv (slam/core/gnss.h), "" when absent
};

// Opens a TUM (rgb.txt) or EuRoC (mav0/cam0/data.csv) folder. Camera from
// camera.yaml (ORB-SLAM layout) in the root, else EuRoC's sensor.yaml, else
// `fallback_camera_yaml` when given. Throws InputError naming the file (and
// line) for a malformed index, timestamps that do not increase strictly, a
// camera model other than pinhole with radial-tangential distortion, or a
// file that is not a regular file (a FIFO would block).
Sequence OpenSequence(const std::string& root,
                      const std::string& fallback_camera_yaml = "");

// The sequence's ground truth as camera poses: TUM's groundtruth.txt, or
// EuRoC's body poses moved to the camera by body_from_cam; empty when none.
std::vector<StampedPose> ReadSequenceGroundTruth(const Sequence& sequence);

}  // namespace ptisim::slam
