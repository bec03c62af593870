#pragma once
// A rendered sequence as a ROS 1 bag (Debian's rosbag_storage): the camera's
// images and calibration, the IMU, the GNSS fixes, and the true poses as
// PoseStamped and /tf. Topics:
//   /cam0/image_raw           sensor_msgs/Image (rgb8), frame cam0
//   /cam0/camera_info         sensor_msgs/CameraInfo (plumb_bob), one per image
//   /imu0                     sensor_msgs/Imu (no orientation), frame imu0
//   /gnss                     sensor_msgs/NavSatFix, frame gnss
//   /groundtruth/pose         geometry_msgs/PoseStamped, world_from_cam in world (ENU)
//   /tf                       tf2_msgs/TFMessage, world -> cam0 at every image
// ROS time cannot be 0, so the bag's clock is the sequence's plus
// `clock_origin_ns` (the flight's UTC start): message t = origin + t_ns.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/sensors/gnss.h"
#include "sim/sensors/imu.h"
#include "slam/core/camera.h"
#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::sim {

class RosbagWriter {
 public:
  // Opens `path` for writing (InputError naming it when it cannot be).
  RosbagWriter(const std::string& path, const slam::Camera& camera,
               slam::TimestampNs clock_origin_ns);
  ~RosbagWriter();
  RosbagWriter(const RosbagWriter&) = delete;
  RosbagWriter& operator=(const RosbagWriter&) = delete;

  // One frame: the 8-bit RGB image, its camera info, its true pose and tf.
  void AddFrame(slam::TimestampNs t_ns, const cv::Mat& rgb,
                const slam::Rigid3d& world_from_cam);
  void AddImu(const std::vector<ImuSample>& samples, const ImuOptions& options);
  void AddGnss(const std::vector<GnssFix>& fixes);
  // Writes the index and closes the file.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptisim::sim
