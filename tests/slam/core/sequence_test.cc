#include "slam/core/sequence.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "slam/core/error.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ptisim_sequence_test_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

TEST(Sequence, TumTrajectoryRoundTripKeepsNanoseconds) {
  const std::string dir = TempDir("tum");
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.t_ns = 1305031102175304000LL + i * 50'000'000LL + 7;
    p.world_from_cam = LookAt({1.0 + i, -2.0, 1.5}, {0, 0, 1});
    poses.push_back(p);
  }
  WriteTumTrajectory(dir + "/gt.txt", poses);
  const std::vector<StampedPose> back = ReadTumTrajectory(dir + "/gt.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, poses[i].t_ns);
    EXPECT_NEAR(
        (back[i].world_from_cam.translation - poses[i].world_from_cam.translation).norm(),
        0, 1e-8);
    EXPECT_NEAR(
        back[i].world_from_cam.rotation.angularDistance(poses[i].world_from_cam.rotation),
        0, 1e-8);
  }
}

TEST(Sequence, MalformedTrajectoryNamesLine) {
  const std::string dir = TempDir("bad");
  std::ofstream(dir + "/gt.txt") << "# header\n0.0 1 2 3 0 0 0 1\n0.05 1 2 x 0 0 0 1\n";
  try {
    ReadTumTrajectory(dir + "/gt.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gt.txt:3"), std::string::npos) << e.what();
  }
}

TEST(Sequence, CameraSettingsRoundTrip) {
  const std::string dir = TempDir("cam");
  Camera c = Camera::FromFov(640, 480, 78);
  c.k1 = -0.1;
  c.p2 = 0.001;
  WriteOrbSlamCameraYaml(dir + "/camera.yaml", c, 20.0);
  double fps = 0;
  const Camera a = ReadOrbSlamCameraYaml(dir + "/camera.yaml", &fps);
  EXPECT_NEAR(a.fx, c.fx, 1e-6);
  EXPECT_NEAR(a.k1, c.k1, 1e-9);
  EXPECT_NEAR(a.p2, c.p2, 1e-9);
  EXPECT_EQ(a.width, 640);
  EXPECT_DOUBLE_EQ(fps, 20.0);
  WriteEurocSensorYaml(dir + "/sensor.yaml", c, 20.0);
  const Camera b = ReadEurocSensorYaml(dir + "/sensor.yaml", &fps);
  EXPECT_NEAR(b.cy, c.cy, 1e-6);
  EXPECT_NEAR(b.k1, c.k1, 1e-9);
  EXPECT_EQ(b.height, 480);
}

TEST(Sequence, OpensTumAndEurocFolders) {
  const std::string tum = TempDir("tumseq");
  std::ofstream(tum + "/rgb.txt")
      << "# c\n0.000000 rgb/0.000000.png\n0.050000 rgb/0.050000.png\n";
  WriteOrbSlamCameraYaml(tum + "/camera.yaml", Camera::FromFov(64, 48, 60), 20.0);
  const Sequence a = OpenSequence(tum);
  EXPECT_EQ(a.layout, "tum");
  ASSERT_EQ(a.frames.size(), 2u);
  EXPECT_EQ(a.frames[1].t_ns, 50'000'000);
  EXPECT_EQ(a.camera.width, 64);

  const std::string euroc = TempDir("eurocseq");
  fs::create_directories(euroc + "/mav0/cam0/data");
  std::ofstream(euroc + "/mav0/cam0/data.csv")
      << "#timestamp [ns],filename\n100,100.png\n200,200.png\n";
  WriteEurocSensorYaml(euroc + "/mav0/cam0/sensor.yaml", Camera::FromFov(64, 48, 60),
                       10.0);
  const Sequence b = OpenSequence(euroc);
  EXPECT_EQ(b.layout, "euroc");
  EXPECT_EQ(b.frames[0].t_ns, 100);
  EXPECT_DOUBLE_EQ(b.fps, 10.0);

  EXPECT_THROW(OpenSequence(TempDir("empty")), InputError);
}

}  // namespace
}  // namespace ptisim::slam
