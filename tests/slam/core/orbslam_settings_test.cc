// The ORB-SLAM settings files we write, read as ORB-SLAM2 and ORB-SLAM3 (v1.0)
// read them: with cv::FileStorage, and their parsers' rules on types and
// required keys (Tracking::ParseCamParamFile / ParseORBParamFile and the
// viewer's parsers for the old layout; Settings::readParameter for v1.0,
// which ORB-SLAM3 takes when File.version is "1.0").

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "slam/core/camera_yaml.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

const OrbSlamExtractorSettings kOrb{1500, 1.2, 8, 20, 7};

// Integral intrinsics on purpose: "%g" would write 500 and 0, which
// cv::FileStorage reads as integers.
Camera IntegralCamera() {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 500;
  c.cx = 320;
  c.cy = 240;
  return c;
}

std::string Written(const std::string& name, bool v1, const Camera& c, double fps) {
  const fs::path dir = fs::temp_directory_path() / "ptisim_orbslam_settings_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  if (v1) {
    WriteOrbSlam3CameraYaml(path, c, fps, kOrb);
  } else {
    WriteOrbSlamCameraYaml(path, c, fps, kOrb);
  }
  return path;
}

const std::vector<std::string> kViewerKeys = {
    "Viewer.KeyFrameSize", "Viewer.KeyFrameLineWidth", "Viewer.GraphLineWidth",
    "Viewer.PointSize",    "Viewer.CameraSize",        "Viewer.CameraLineWidth",
    "Viewer.ViewpointX",   "Viewer.ViewpointY",        "Viewer.ViewpointZ",
    "Viewer.ViewpointF"};

void ExpectInt(const cv::FileStorage& fs, const std::string& key) {
  EXPECT_TRUE(fs[key].isInt()) << key << " must be an integer";
}
void ExpectReal(const cv::FileStorage& fs, const std::string& key) {
  EXPECT_TRUE(fs[key].isReal()) << key << " must be a real (isReal)";
}
// Settings::readParameter<float> takes a real or an integer.
void ExpectNumber(const cv::FileStorage& fs, const std::string& key) {
  EXPECT_TRUE(fs[key].isReal() || fs[key].isInt()) << key << " must be a number";
}
void ExpectString(const cv::FileStorage& fs, const std::string& key,
                  const std::string& value) {
  ASSERT_TRUE(fs[key].isString()) << key << " must be a string";
  EXPECT_EQ(fs[key].string(), value) << key;
}

TEST(OrbSlamSettings, OldLayoutPassesOrbSlam2And3Parsers) {
  const Camera c = IntegralCamera();
  cv::FileStorage fs(Written("camera.yaml", false, c, 20.0), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  // Without File.version ORB-SLAM3 takes this layout.
  EXPECT_TRUE(fs["File.version"].empty());
  ExpectString(fs, "Camera.type", "PinHole");
  for (const char* k : {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"}) {
    ExpectReal(fs, std::string("Camera.") + k);
  }
  EXPECT_DOUBLE_EQ(fs["Camera.fx"].real(), 500.0);
  EXPECT_DOUBLE_EQ(fs["Camera.cy"].real(), 240.0);
  ExpectNumber(fs, "Camera.fps");
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera.fps"]), 20.0);
  ExpectInt(fs, "Camera.width");
  ExpectInt(fs, "Camera.height");
  ExpectInt(fs, "Camera.RGB");
  for (const char* k : {"nFeatures", "nLevels", "iniThFAST", "minThFAST"}) {
    ExpectInt(fs, std::string("ORBextractor.") + k);
  }
  ExpectReal(fs, "ORBextractor.scaleFactor");
  EXPECT_EQ(static_cast<int>(fs["ORBextractor.nFeatures"]), 1500);
  EXPECT_DOUBLE_EQ(fs["ORBextractor.scaleFactor"].real(), 1.2);
  for (const std::string& k : kViewerKeys) ExpectReal(fs, k);
}

TEST(OrbSlamSettings, Version1LayoutPassesOrbSlam3Settings) {
  const Camera c = IntegralCamera();
  // A rate that is not whole (a preview with --stride 3) becomes an integer.
  cv::FileStorage fs(Written("camera_orbslam3.yaml", true, c, 20.0 / 3),
                     cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  ExpectString(fs, "File.version", "1.0");
  ExpectString(fs, "Camera.type", "PinHole");
  for (const char* k : {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"}) {
    ExpectNumber(fs, std::string("Camera1.") + k);
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["Camera1.fx"]), 500.0);
  for (const char* k : {"Camera.width", "Camera.height", "Camera.fps", "Camera.RGB"}) {
    ExpectInt(fs, k);
  }
  EXPECT_EQ(static_cast<int>(fs["Camera.fps"]), 7);
  for (const char* k : {"nFeatures", "nLevels", "iniThFAST", "minThFAST"}) {
    ExpectInt(fs, std::string("ORBextractor.") + k);
  }
  ExpectNumber(fs, "ORBextractor.scaleFactor");
  for (const std::string& k : kViewerKeys) ExpectNumber(fs, k);
}

// Settings::readIMU: four reals, the rate, and IMU.T_b_c1 as a 4x4 matrix.
TEST(OrbSlamSettings, Version1LayoutCarriesTheImuForMonocularInertial) {
  OrbSlamImuSettings imu;
  imu.noise_gyro = 2.4e-4;
  imu.noise_acc = 1.8e-3;
  imu.gyro_walk = 1.9393e-5;
  imu.acc_walk = 3e-3;
  imu.frequency = 200;
  imu.imu_from_cam.translation = {0.1, 0.0, -0.05};
  const fs::path path = fs::temp_directory_path() / "ptisim_orbslam_settings_imu.yaml";
  WriteOrbSlam3CameraYaml(path.string(), IntegralCamera(), 20.0, kOrb, &imu);
  cv::FileStorage fs(path.string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  for (const char* k : {"NoiseGyro", "NoiseAcc", "GyroWalk", "AccWalk", "Frequency"}) {
    ExpectNumber(fs, std::string("IMU.") + k);
  }
  EXPECT_DOUBLE_EQ(fs["IMU.NoiseGyro"].real(), 2.4e-4);
  EXPECT_DOUBLE_EQ(fs["IMU.Frequency"].real(), 200.0);
  const cv::Mat t = fs["IMU.T_b_c1"].mat();
  ASSERT_EQ(t.rows, 4);
  ASSERT_EQ(t.cols, 4);
  ASSERT_EQ(t.type(), CV_32F);  // ORB-SLAM3's Converter reads floats
  EXPECT_FLOAT_EQ(t.at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(t.at<float>(0, 3), 0.1f);
  EXPECT_FLOAT_EQ(t.at<float>(2, 3), -0.05f);
  EXPECT_FLOAT_EQ(t.at<float>(3, 3), 1.0f);
  // Without an IMU the keys are absent (readIMU runs for inertial sensors only).
  cv::FileStorage plain(Written("no_imu.yaml", true, IntegralCamera(), 20.0),
                        cv::FileStorage::READ);
  EXPECT_TRUE(plain["IMU.NoiseGyro"].empty());
}

TEST(OrbSlamSettings, BothLayoutsReadBackAsTheSameCamera) {
  Camera c = Camera::FromFov(800, 600, 78);
  c.k1 = -0.12;
  c.p2 = 1e-4;
  for (const bool v1 : {false, true}) {
    double fps = 0;
    const Camera r = ReadOrbSlamCameraYaml(Written("both.yaml", v1, c, 20.0), &fps);
    EXPECT_EQ(r.fx, c.fx) << v1;  // 17 digits: bit for bit
    EXPECT_EQ(r.cx, c.cx) << v1;
    EXPECT_EQ(r.k1, c.k1) << v1;
    EXPECT_EQ(r.p2, c.p2) << v1;
    EXPECT_EQ(r.width, 800) << v1;
    EXPECT_EQ(r.height, 600) << v1;
    EXPECT_DOUBLE_EQ(fps, 20.0) << v1;
  }
}

}  // namespace
}  // namespace ptisim::slam
