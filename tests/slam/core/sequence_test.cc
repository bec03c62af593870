#include "slam/core/sequence.h"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/core/text_file.h"
#include "tests/testing/expect_input_error.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

// ORB-SLAM's extractor keys of the settings files written here.
const OrbSlamExtractorSettings kOrb{1500, 1.2, 8, 20, 7};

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

TEST(Sequence, TumTimestampsKeepTheirSign) {
  EXPECT_EQ(FormatTumTimestamp(1'500'000'000), "1.500000000");
  EXPECT_EQ(FormatTumTimestamp(-500'000'000), "-0.500000000");  // was "0.500000000"
  EXPECT_EQ(FormatTumTimestamp(-1'000'000'001), "-1.000000001");
  EXPECT_EQ(FormatTumTimestamp(INT64_MIN), "-9223372036.854775808");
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
  WriteOrbSlamCameraYaml(dir + "/camera.yaml", c, 20.0, kOrb);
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
  WriteOrbSlamCameraYaml(tum + "/camera.yaml", Camera::FromFov(64, 48, 60), 20.0, kOrb);
  const Sequence a = OpenSequence(tum);
  EXPECT_EQ(a.layout, "tum");
  ASSERT_EQ(a.frames.size(), 2u);
  EXPECT_EQ(a.frames[1].t_ns, 50'000'000);
  EXPECT_EQ(a.frames[1].index_line, 3);
  EXPECT_EQ(a.index_path, tum + "/rgb.txt");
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

// `text` with its first `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

// Replaces the first `from` in the file at `path` by `to`.
void EditFile(const std::string& path, const std::string& from, const std::string& to) {
  const std::string text = Replaced(ReadTextFile(path), from, to);
  std::ofstream(path) << text;
}

// A TUM folder with `rgb` as its rgb.txt and a 64x48 camera.yaml.
std::string TumFolder(const std::string& name, const std::string& rgb) {
  const std::string dir = TempDir(name);
  std::ofstream(dir + "/rgb.txt") << rgb;
  WriteOrbSlamCameraYaml(dir + "/camera.yaml", Camera::FromFov(64, 48, 60), 20.0, kOrb);
  return dir;
}

// A EuRoC folder with `data_csv` as its cam0/data.csv and `sensor_yaml` (a
// PTI-Sim 64x48 sensor.yaml when empty).
std::string EurocFolder(const std::string& name, const std::string& data_csv,
                        const std::string& sensor_yaml = "") {
  const std::string dir = TempDir(name);
  fs::create_directories(dir + "/mav0/cam0/data");
  std::ofstream(dir + "/mav0/cam0/data.csv") << data_csv;
  if (sensor_yaml.empty()) {
    WriteEurocSensorYaml(dir + "/mav0/cam0/sensor.yaml", Camera::FromFov(64, 48, 60),
                         20.0);
  } else {
    std::ofstream(dir + "/mav0/cam0/sensor.yaml") << sensor_yaml;
  }
  return dir;
}

TEST(Sequence, RefusesFilesThatAreNotRegular) {
  const std::string dir = TempDir("special");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0600), 0);
  testing::ExpectInputError([&] { RequireRegularFile(dir + "/fifo"); },
                            {dir + "/fifo", "a FIFO", "not a regular file"});
  fs::create_directories(dir + "/folder");
  testing::ExpectInputError([&] { RequireRegularFile(dir + "/folder"); }, {"a folder"});
  testing::ExpectInputError([&] { RequireRegularFile("/dev/null"); },
                            {"/dev/null", "a device"});
  std::ofstream(dir + "/plain") << "x";
  RequireRegularFile(dir + "/plain");
  RequireRegularFile(dir + "/missing");  // left to the caller's open

  // An index that is a folder was read as empty: "no frames", unnamed.
  const std::string tum = TumFolder("folder_index", "");
  fs::remove(tum + "/rgb.txt");
  fs::create_directories(tum + "/rgb.txt");
  testing::ExpectInputError([&] { OpenSequence(tum); }, {"rgb.txt", "a folder"});
}

TEST(Sequence, RefusesTimestampsThatDoNotIncrease) {
  const std::string dup = TumFolder("dup", "# c\n0.05 rgb/a.png\n0.050000 rgb/b.png\n");
  testing::ExpectInputError(
      [&] { OpenSequence(dup); },
      {"rgb.txt:3", "timestamp", "(line 2)", "strictly increasing"});
  const std::string back = EurocFolder("back", "#t,f\n200,a.png\n\n100,b.png\n");
  testing::ExpectInputError([&] { OpenSequence(back); },
                            {"data.csv:4", "timestamp", "(line 2)"});
}

TEST(Sequence, RefusesTimestampsOutsideInt64Nanoseconds) {
  // 1e300 s became -9.2e9 s; 23 digits saturated at INT64_MAX.
  for (const std::string t :
       {"1e300", "-9.3e9", "12345678901234567890123.5", "9223372037.0"}) {
    const std::string dir = TumFolder("range", "0.0 rgb/a.png\n" + t + " rgb/b.png\n");
    testing::ExpectInputError([&] { OpenSequence(dir); },
                              {"rgb.txt:2", "timestamp", "int64"});
  }
  const std::string euroc =
      EurocFolder("digits", "1,a.png\n12345678901234567890123,b.png\n");
  testing::ExpectInputError([&] { OpenSequence(euroc); },
                            {"data.csv:2", "timestamp", "int64"});
  const std::string junk = EurocFolder("junk", "1,a.png\n2x,b.png\n");
  testing::ExpectInputError([&] { OpenSequence(junk); }, {"data.csv:2", "timestamp"});
  // The largest stamps that fit keep every nanosecond; ".5" has no whole part.
  const Sequence ok =
      OpenSequence(TumFolder("edge", ".5 rgb/a.png\n9223372036.854775807 rgb/b.png\n"));
  EXPECT_EQ(ok.frames[0].t_ns, 500'000'000);
  EXPECT_EQ(ok.frames[1].t_ns, 9'223'372'036'854'775'807LL);
}

// A minimal sensor.yaml that tests edit.
const char kSensorYaml[] =
    "%YAML:1.0\nresolution: [64, 48]\nintrinsics: [50, 50, 32, 24]\n"
    "distortion_coefficients: [0, 0, 0, 0]\n";

TEST(Sequence, RefusesCameraModelsNotImplemented) {
  const std::string tum = TumFolder("kb8", "0.0 rgb/a.png\n");
  EditFile(tum + "/camera.yaml", "\"PinHole\"", "\"KannalaBrandt8\"");
  testing::ExpectInputError(
      [&] { OpenSequence(tum); },
      {"camera.yaml:7", "Camera.type", "KannalaBrandt8", "not implemented", "pinhole"});
  for (const std::string model :
       {"camera_model: fisheye", "distortion_model: equidistant"}) {
    const std::string sensor =
        Replaced(kSensorYaml, "intrinsics", model + "\nintrinsics");
    testing::ExpectInputError(
        [&] { OpenSequence(EurocFolder("model", "1,a.png\n", sensor)); },
        {"sensor.yaml:3", model.substr(0, model.find(':')),
         "'" + model.substr(model.find(' ') + 1) + "' is not implemented"});
  }
}

TEST(Sequence, RefusesMalformedCameraNumbers) {
  // yaml-cpp's own exception escaped before: exit code 1 without a file.
  const std::string fifty = Replaced(kSensorYaml, "[50, 50,", "[50, fifty,");
  testing::ExpectInputError(
      [&] { OpenSequence(EurocFolder("fifty", "1,a.png\n", fifty)); },
      {"sensor.yaml:3", "intrinsics", "expected a number"});
  const std::string huge = Replaced(kSensorYaml, "[64, 48]", "[20000, 48]");
  testing::ExpectInputError([&] { OpenSequence(EurocFolder("huge", "1,a.png\n", huge)); },
                            {"sensor.yaml:2", "resolution", "[1, 16384]"});
  const std::string tum = TumFolder("wide", "0.0 rgb/a.png\n");
  EditFile(tum + "/camera.yaml", "Camera.width: 64", "Camera.width: 1e300");
  testing::ExpectInputError([&] { OpenSequence(tum); },
                            {"camera.yaml:18", "Camera.width", "[1, 16384]"});
  // A list at the top level: cv::FileStorage asserted (the fuzzer's finding).
  const std::string list = TumFolder("list", "0.0 rgb/a.png\n");
  slam::WriteTextFile(list + "/camera.yaml", "%YAML:1.0\n[640, 480]:");
  testing::ExpectInputError([&] { OpenSequence(list); },
                            {"camera.yaml", "top level must be a mapping"});
}

TEST(Sequence, ReadsEurocGroundTruthAsCameraPoses) {
  const std::string dir = TempDir("euroc_gt");
  // EuRoC's order: t_ns, position, quaternion w x y z, then velocity and biases.
  std::ofstream(dir + "/gt.csv")
      << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], ...\n"
         "1403636579758555392,1,2,3,0.7071067811865476,0,0,0.7071067811865476,"
         "0,0,0,0,0,0,0,0,0\n"
         "1403636579763555584,1.5,2,3,1,0,0,0\n";
  const std::vector<StampedPose> poses = ReadEurocGroundTruth(dir + "/gt.csv");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].t_ns, 1403636579758555392LL);
  EXPECT_EQ(poses[1].t_ns, 1403636579763555584LL);
  EXPECT_NEAR((poses[0].world_from_cam.translation - Eigen::Vector3d(1, 2, 3)).norm(), 0,
              1e-12);
  // 90 degrees about z: the body's x axis points along the world's y.
  EXPECT_NEAR((poses[0].world_from_cam.rotation * Eigen::Vector3d::UnitX() -
               Eigen::Vector3d::UnitY())
                  .norm(),
              0, 1e-12);
  // With a camera 10 cm along the body's x: world_from_cam = world_from_body * T_BS.
  const Rigid3d body_from_cam(Eigen::Quaterniond::Identity(), {0.1, 0, 0});
  const std::vector<StampedPose> cam =
      ReadEurocGroundTruth(dir + "/gt.csv", body_from_cam);
  EXPECT_NEAR((cam[0].world_from_cam.translation - Eigen::Vector3d(1, 2.1, 3)).norm(), 0,
              1e-12);

  // Malformed lines: the content, the line it is on, and what must be named.
  const struct {
    const char* text;
    const char* where;
    const char* what;
  } kBad[] = {{"#t\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n", "bad.csv:3", "at least 8 values"},
              {"1,0,0,0,1,0,0,0\n2,0,0,nan,1,0,0,0\n", "bad.csv:2", "not a number"},
              {"1,0,0,0,0,0,0,0\n", "bad.csv:1", "zero quaternion"},
              {"123456789012345678901234,0,0,0,1,0,0,0\n", "bad.csv:1", "timestamp"}};
  for (const auto& bad : kBad) {
    std::ofstream(dir + "/bad.csv") << bad.text;
    testing::ExpectInputError([&] { ReadEurocGroundTruth(dir + "/bad.csv"); },
                              {bad.where, bad.what});
  }
}

TEST(Sequence, EurocGroundTruthOfTheSequenceUsesSensorYamlBodyFromCam) {
  const std::string sensor = Replaced(
      kSensorYaml, "resolution",
      "T_BS:\n  cols: 4\n  rows: 4\n"
      "  data: [0, -1, 0, 0.1, 1, 0, 0, 0.2, 0, 0, 1, 0.3, 0, 0, 0, 1]\nresolution");
  const std::string dir = EurocFolder("body", "100,a.png\n200,b.png\n", sensor);
  fs::create_directories(dir + "/mav0/state_groundtruth_estimate0");
  std::ofstream(dir + "/mav0/state_groundtruth_estimate0/data.csv")
      << "#t\n100,1,0,0,1,0,0,0\n200,2,0,0,1,0,0,0\n";
  const Sequence seq = OpenSequence(dir);
  const std::vector<StampedPose> truth = ReadSequenceGroundTruth(seq);
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_NEAR(
      (truth[1].world_from_cam.translation - Eigen::Vector3d(2.1, 0.2, 0.3)).norm(), 0,
      1e-12);
  EXPECT_NEAR((truth[1].world_from_cam.rotation * Eigen::Vector3d::UnitX() -
               Eigen::Vector3d::UnitY())
                  .norm(),
              0, 1e-12);

  const std::string skew = Replaced(sensor, "[0, -1, 0", "[2, -1, 0");
  testing::ExpectInputError(
      [&] { OpenSequence(EurocFolder("skew", "100,a.png\n", skew)); },
      {"sensor.yaml:5", "T_BS.data", "not a rigid transform"});
}

}  // namespace
}  // namespace ptisim::slam
