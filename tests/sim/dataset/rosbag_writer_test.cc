// The ROS 1 bag of a sequence, read back with Debian's rosbag API: topics,
// counts, stamps on the bag's clock, and the messages' contents.

#include "sim/dataset/rosbag_writer.h"

#include <filesystem>
#include <map>

#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_msgs/TFMessage.h>

#include "tests/testing/still_motion.h"

namespace fs = std::filesystem;

namespace ptisim::sim {
namespace {

constexpr slam::TimestampNs kOrigin = 1'634'279'400'000'000'000;  // 2021-10-15 06:30 UTC

TEST(RosbagWriter, ReadsBackWithTheTopicsCountsStampsAndContents) {
  const std::string path =
      (fs::temp_directory_path() / "ptisim_rosbag_writer_test.bag").string();
  const slam::Camera camera = slam::Camera::FromFov(32, 24, 60);
  cv::Mat rgb(24, 32, CV_8UC3);
  for (int y = 0; y < rgb.rows; ++y) {
    for (int x = 0; x < rgb.cols; ++x) rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(x, y, 7);
  }
  const slam::Rigid3d pose(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(1.0, -2.0, 1.5));
  ImuOptions imu_options;
  const std::vector<ImuSample> imu = SimulateImu(testing::AtRest, 0.1, imu_options);
  GnssFix fix;
  fix.t_ns = 200'000'000;
  fix.wgs84 = {30.5, 114.3, 41.0};
  fix.accuracy_horizontal_m = 2.5;
  fix.accuracy_vertical_m = 5.0;
  {
    RosbagWriter writer(path, camera, kOrigin);
    for (int k = 0; k < 3; ++k) writer.AddFrame(k * 50'000'000LL, rgb, pose);
    writer.AddImu(imu, imu_options);
    writer.AddGnss({fix});
    writer.Close();
  }
  rosbag::Bag bag(path);
  rosbag::View view(bag);
  std::map<std::string, int> counts;
  ros::Time previous;
  for (const rosbag::MessageInstance& m : view) {
    ++counts[m.getTopic()];
    EXPECT_GE(m.getTime(), previous) << "the view is in time order";
    previous = m.getTime();
    if (const auto image = m.instantiate<sensor_msgs::Image>()) {
      EXPECT_EQ(image->encoding, "rgb8");
      EXPECT_EQ(image->width, 32u);
      EXPECT_EQ(image->step, 96u);
      ASSERT_EQ(image->data.size(), 32u * 24u * 3u);
      EXPECT_EQ(image->data[3 * (5 * 32 + 9)], 9);  // pixel (9, 5): R = x
      EXPECT_EQ(image->data[3 * (5 * 32 + 9) + 1], 5);
      EXPECT_EQ(image->header.stamp, m.getTime());
    } else if (const auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
      EXPECT_DOUBLE_EQ(info->K[0], camera.fx);
      EXPECT_DOUBLE_EQ(info->K[5], camera.cy);
      EXPECT_EQ(info->distortion_model, "plumb_bob");
    } else if (const auto p = m.instantiate<geometry_msgs::PoseStamped>()) {
      EXPECT_DOUBLE_EQ(p->pose.position.y, -2.0);
      EXPECT_DOUBLE_EQ(p->pose.orientation.w, pose.rotation.w());
      EXPECT_EQ(p->header.frame_id, "world");
    } else if (const auto s = m.instantiate<sensor_msgs::Imu>()) {
      const ImuSample& truth = imu[counts["/imu0"] - 1];
      EXPECT_EQ(s->header.stamp.toNSec(), static_cast<uint64_t>(kOrigin + truth.t_ns));
      EXPECT_DOUBLE_EQ(s->linear_acceleration.z, truth.accel_mps2.z());
      EXPECT_DOUBLE_EQ(s->angular_velocity.x, truth.gyro_radps.x());
      EXPECT_EQ(s->orientation_covariance[0], -1.0);
    } else if (const auto g = m.instantiate<sensor_msgs::NavSatFix>()) {
      EXPECT_DOUBLE_EQ(g->latitude, 30.5);
      EXPECT_DOUBLE_EQ(g->position_covariance[8], 25.0);
      EXPECT_EQ(g->header.stamp.toNSec(), static_cast<uint64_t>(kOrigin + 200'000'000));
    } else if (const auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
      ASSERT_EQ(tf->transforms.size(), 1u);
      EXPECT_EQ(tf->transforms[0].child_frame_id, "cam0");
      EXPECT_DOUBLE_EQ(tf->transforms[0].transform.translation.x, 1.0);
    }
  }
  EXPECT_EQ(counts["/cam0/image_raw"], 3);
  EXPECT_EQ(counts["/cam0/camera_info"], 3);
  EXPECT_EQ(counts["/groundtruth/pose"], 3);
  EXPECT_EQ(counts["/tf"], 3);
  EXPECT_EQ(counts["/imu0"], 21);
  EXPECT_EQ(counts["/gnss"], 1);
  EXPECT_EQ(view.getBeginTime().toNSec(), static_cast<uint64_t>(kOrigin));
}

}  // namespace
}  // namespace ptisim::sim
