#include "sim/dataset/rosbag_writer.h"

#include <cstring>

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>

#include "slam/core/check.h"
#include "slam/core/error.h"

namespace ptisim::sim {

struct RosbagWriter::Impl {
  std::string path;
  rosbag::Bag bag;
  slam::Camera camera;
  slam::TimestampNs origin_ns = 0;

  ros::Time Stamp(slam::TimestampNs t_ns) const {
    ros::Time t;
    t.fromNSec(static_cast<uint64_t>(origin_ns + t_ns));
    return t;
  }
};

namespace {

void SetPose(const slam::Rigid3d& pose, geometry_msgs::Pose* out) {
  out->position.x = pose.translation.x();
  out->position.y = pose.translation.y();
  out->position.z = pose.translation.z();
  out->orientation.x = pose.rotation.x();
  out->orientation.y = pose.rotation.y();
  out->orientation.z = pose.rotation.z();
  out->orientation.w = pose.rotation.w();
}

sensor_msgs::CameraInfo CameraInfo(const slam::Camera& c) {
  sensor_msgs::CameraInfo info;
  info.width = static_cast<uint32_t>(c.width);
  info.height = static_cast<uint32_t>(c.height);
  info.distortion_model = "plumb_bob";
  info.D = {c.k1, c.k2, c.p1, c.p2, c.k3};
  info.K = {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {c.fx, 0.0, c.cx, 0.0, 0.0, c.fy, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

}  // namespace

RosbagWriter::RosbagWriter(const std::string& path, const slam::Camera& camera,
                           slam::TimestampNs clock_origin_ns)
    : impl_(std::make_unique<Impl>()) {
  // ROS time is unsigned seconds and nanoseconds from 1970, at least 1 ns.
  PTISIM_CHECK(clock_origin_ns > 0) << "a bag's clock must start after 1970";
  impl_->path = path;
  impl_->camera = camera;
  impl_->origin_ns = clock_origin_ns;
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw slam::InputError(slam::InputLocation{path, 0, 0, ""},
                           std::string("cannot write the bag: ") + e.what());
  }
}

RosbagWriter::~RosbagWriter() = default;

void RosbagWriter::AddFrame(slam::TimestampNs t_ns, const cv::Mat& rgb,
                            const slam::Rigid3d& world_from_cam) {
  PTISIM_CHECK(rgb.type() == CV_8UC3) << "expected an 8-bit RGB image";
  const ros::Time stamp = impl_->Stamp(t_ns);
  sensor_msgs::Image image;
  image.header.stamp = stamp;
  image.header.frame_id = "cam0";
  image.width = static_cast<uint32_t>(rgb.cols);
  image.height = static_cast<uint32_t>(rgb.rows);
  image.encoding = "rgb8";
  image.step = static_cast<uint32_t>(rgb.cols * 3);
  image.data.resize(static_cast<size_t>(image.step) * image.height);
  for (int y = 0; y < rgb.rows; ++y) {
    std::memcpy(&image.data[static_cast<size_t>(y) * image.step], rgb.ptr(y), image.step);
  }
  impl_->bag.write("/cam0/image_raw", stamp, image);
  sensor_msgs::CameraInfo info = CameraInfo(impl_->camera);
  info.header = image.header;
  impl_->bag.write("/cam0/camera_info", stamp, info);
  geometry_msgs::PoseStamped pose;
  pose.header.stamp = stamp;
  pose.header.frame_id = "world";
  SetPose(world_from_cam, &pose.pose);
  impl_->bag.write("/groundtruth/pose", stamp, pose);
  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped transform;
  transform.header = pose.header;
  transform.child_frame_id = "cam0";
  transform.transform.translation.x = pose.pose.position.x;
  transform.transform.translation.y = pose.pose.position.y;
  transform.transform.translation.z = pose.pose.position.z;
  transform.transform.rotation = pose.pose.orientation;
  tf.transforms.push_back(transform);
  impl_->bag.write("/tf", stamp, tf);
}

void RosbagWriter::AddImu(const std::vector<ImuSample>& samples,
                          const ImuOptions& options) {
  // Per-sample variances of the white noise: density^2 * rate.
  const double gyro_var = options.noise.gyro_noise_density *
                          options.noise.gyro_noise_density * options.rate_hz;
  const double accel_var = options.noise.accel_noise_density *
                           options.noise.accel_noise_density * options.rate_hz;
  for (const ImuSample& s : samples) {
    sensor_msgs::Imu imu;
    imu.header.stamp = impl_->Stamp(s.t_ns);
    imu.header.frame_id = "imu0";
    imu.orientation_covariance[0] = -1.0;  // no orientation estimate
    imu.angular_velocity.x = s.gyro_radps.x();
    imu.angular_velocity.y = s.gyro_radps.y();
    imu.angular_velocity.z = s.gyro_radps.z();
    imu.linear_acceleration.x = s.accel_mps2.x();
    imu.linear_acceleration.y = s.accel_mps2.y();
    imu.linear_acceleration.z = s.accel_mps2.z();
    for (int i = 0; i < 3; ++i) {
      imu.angular_velocity_covariance[4 * i] = gyro_var;
      imu.linear_acceleration_covariance[4 * i] = accel_var;
    }
    impl_->bag.write("/imu0", imu.header.stamp, imu);
  }
}

void RosbagWriter::AddGnss(const std::vector<GnssFix>& fixes) {
  for (const GnssFix& f : fixes) {
    sensor_msgs::NavSatFix fix;
    fix.header.stamp = impl_->Stamp(f.t_ns);
    fix.header.frame_id = "gnss";
    fix.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
    fix.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
    fix.latitude = f.wgs84.latitude_deg;
    fix.longitude = f.wgs84.longitude_deg;
    fix.altitude = f.wgs84.altitude_m;
    const double h2 = f.accuracy_horizontal_m * f.accuracy_horizontal_m;
    fix.position_covariance = {h2,  0.0, 0.0,
                               0.0, h2,  0.0,
                               0.0, 0.0, f.accuracy_vertical_m * f.accuracy_vertical_m};
    fix.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
    impl_->bag.write("/gnss", fix.header.stamp, fix);
  }
}

void RosbagWriter::Close() { impl_->bag.close(); }

}  // namespace ptisim::sim
