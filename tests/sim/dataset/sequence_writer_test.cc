#include "sim/dataset/sequence_writer.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/render/renderer.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/core/sequence.h"
#include "tests/testing/still_motion.h"
#include "tests/testing/synthetic_scenes.h"

namespace fs = std::filesystem;

namespace ptisim::sim {
namespace {

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ptisim_writer_test_" + name);
  fs::remove_all(p);
  return p.string();
}

struct Rendered {
  Scene scene = testing::MakeTwoBoxScene();
  slam::Camera camera = slam::Camera::FromFov(160, 120, 70);
  std::vector<RenderedFrame> frames;
  Rendered() {
    const Renderer renderer(scene, Renderer::Options{});
    for (int i = 0; i < 3; ++i) {
      RenderRequest r;
      r.camera = camera;
      r.world_from_cam = slam::LookAt({4.0, -3.0 + 0.2 * i, 1.5}, {1.2, 0.4, 0.5});
      r.t_ns = i * 50'000'000LL;
      r.frame_index = i;
      frames.push_back(renderer.Render(r));
    }
  }
};

// The lines of the text file at `path`.
std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(SequenceWriter, WriteThenReadGivesSamePosesAndPixels) {
  const Rendered data;
  const std::string out = TempDir("roundtrip");
  SequenceWriter writer({out}, SequenceWriter::Options{}, data.camera);
  for (const RenderedFrame& f : data.frames) {
    cv::Mat seg = (f.object_class == static_cast<uint8_t>(ObjectClass::kInsulator)) / 255;
    writer.AddFrame(f, seg, FrameTruth{}, LightingRecord{});
  }
  writer.Commit(data.scene, R"({"seed": 1})");
  for (const char* f :
       {"rgb.txt", "depth.txt", "groundtruth.txt", "camera.yaml", "objects.csv",
        "survey.csv", "lighting.csv", "manifest.json", "mav0/cam0/data.csv",
        "mav0/cam0/sensor.yaml", "mav0/state_groundtruth_estimate0/data.csv"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  const std::vector<slam::StampedPose> gt =
      slam::ReadTumTrajectory(out + "/groundtruth.txt");
  for (const std::string layout : {"tum", "euroc"}) {
    // OpenSequence prefers TUM; hide rgb.txt to read the EuRoC layout.
    if (layout == "euroc") fs::rename(out + "/rgb.txt", out + "/rgb.txt.hidden");
    const slam::Sequence seq = slam::OpenSequence(out);
    EXPECT_EQ(seq.layout, layout);
    ASSERT_EQ(seq.frames.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(seq.frames[i].t_ns, data.frames[i].t_ns);
      const cv::Mat rgb = slam::ReadImage(seq.frames[i].image_path);
      EXPECT_EQ(cv::norm(rgb, data.frames[i].rgb, cv::NORM_INF), 0.0) << layout;
      EXPECT_FALSE(seq.frames[i].segmentation_path.empty());
    }
    EXPECT_NEAR(seq.camera.fx, data.camera.fx, 1e-6);
  }
  ASSERT_EQ(gt.size(), 3u);
  // TUM convention check: the pose read back reprojects a scene point to the
  // pixel the renderer drew that point's instance at.
  const Eigen::Vector3d point(0.5, 0.0, 1.0);  // centre of the tower box's -y face
  for (size_t i = 0; i < 3; ++i) {
    const auto px = data.camera.ImgFromCam(gt[i].world_from_cam.Inverse() * point);
    ASSERT_TRUE(px.has_value());
    const int x = static_cast<int>(std::lround(px->x())),
              y = static_cast<int>(std::lround(px->y()));
    EXPECT_EQ(data.frames[i].instance.at<uint16_t>(y, x), 3);
    // masks.txt: three comment lines, then "t masks/<name>" per frame.
    std::istringstream line(Lines(out + "/masks.txt")[3 + i]);
    std::string t, mask_path;
    line >> t >> mask_path;
    EXPECT_EQ(t, slam::FormatTumTimestamp(gt[i].t_ns));
    const cv::Mat mask = slam::ReadImage(out + "/" + mask_path);
    EXPECT_EQ(mask.at<uint16_t>(y, x), 3);
  }
}

// Frames 0.05 s apart up to 10.2 s, where unpadded names ("10.200000.png")
// sort before "2.000000.png".
std::vector<RenderedFrame> FramesAcrossTenSeconds(const Rendered& data) {
  std::vector<RenderedFrame> frames;
  for (const slam::TimestampNs t_ns :
       {0LL, 50'000'000LL, 2'000'000'000LL, 10'200'000'000LL}) {
    RenderedFrame f = data.frames[0];
    f.t_ns = t_ns;
    frames.push_back(f);
  }
  return frames;
}

TEST(SequenceWriter, NamesSortInTimeOrderAndIndexFilesFollowTheConsumersRules) {
  const Rendered data;
  const std::string out = TempDir("names");
  SequenceWriter writer({out}, SequenceWriter::Options{}, data.camera);
  const std::vector<RenderedFrame> frames = FramesAcrossTenSeconds(data);
  for (size_t i = 0; i < frames.size(); ++i) {
    // Segmentation on every other frame only: the index lists those.
    const cv::Mat seg =
        i % 2 == 0 ? cv::Mat(frames[i].rgb.size(), CV_8U, cv::Scalar(1)) : cv::Mat();
    writer.AddFrame(frames[i], seg, FrameTruth{}, LightingRecord{});
  }
  writer.Commit(data.scene, "");
  for (const std::string folder : {"rgb", "depth", "masks", "mav0/cam0/data"}) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out + "/" + folder)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    ASSERT_EQ(names.size(), frames.size()) << folder;
    for (const std::string& n : names) EXPECT_EQ(n.size(), names[0].size()) << n;
    // Sorted by name is sorted by time: the reader lists them in time order.
    const slam::Sequence seq = slam::OpenSequence(out);
    for (size_t i = 0; i < names.size(); ++i) {
      if (folder == "mav0/cam0/data") {
        EXPECT_EQ(std::stoll(names[i].substr(0, 19)), frames[i].t_ns) << names[i];
      } else {
        EXPECT_EQ(names[i], fs::path(seq.frames[i].image_path).filename().string());
      }
    }
  }
  // TUM's files: exactly three comment lines (ORB-SLAM's mono_tum skips three).
  for (const std::string index : {"rgb.txt", "depth.txt", "masks.txt"}) {
    const std::vector<std::string> lines = Lines(out + "/" + index);
    ASSERT_EQ(lines.size(), 3 + frames.size()) << index;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(lines[k][0], '#') << index;
    EXPECT_NE(lines[3][0], '#') << index;
  }
  // mono_euroc opens cam0/data/<line>.png and reads the line as nanoseconds.
  const std::vector<std::string> times = Lines(out + "/timestamps.txt");
  ASSERT_EQ(times.size(), frames.size());
  for (size_t i = 0; i < times.size(); ++i) {
    EXPECT_TRUE(fs::exists(out + "/mav0/cam0/data/" + times[i] + ".png")) << times[i];
    EXPECT_EQ(std::stoll(times[i]), frames[i].t_ns);
  }
  // Segmentation is found through segmentation.txt in both layouts.
  for (const std::string layout : {"tum", "euroc"}) {
    if (layout == "euroc") fs::rename(out + "/rgb.txt", out + "/rgb.txt.hidden");
    const slam::Sequence seq = slam::OpenSequence(out);
    ASSERT_EQ(seq.layout, layout);
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(seq.frames[i].segmentation_path.empty(), i % 2 == 1) << layout << i;
      if (i % 2 == 0) {
        EXPECT_EQ(slam::ReadImage(seq.frames[i].segmentation_path).at<uint8_t>(0, 0), 1);
      }
    }
  }
}

// COLMAP's model: its pinhole projection of a scene point through images.txt's
// pose (cam_from_world) and cameras.txt's intrinsics (pixel centres at +0.5)
// lands 0.5 px right of and below ours.
TEST(SequenceWriter, ColmapModelProjectsLikeTheCameraInColmapsPixelConvention) {
  const Rendered data;
  const std::string out = TempDir("colmap");
  SequenceWriter writer({out}, SequenceWriter::Options{}, data.camera);
  for (const RenderedFrame& f : data.frames) {
    writer.AddFrame(f, cv::Mat(), FrameTruth{}, LightingRecord{});
  }
  writer.Commit(data.scene, "");
  std::vector<std::string> camera;
  for (const std::string& line : Lines(out + "/colmap/cameras.txt")) {
    if (line[0] != '#') camera.push_back(line);
  }
  ASSERT_EQ(camera.size(), 1u);
  std::istringstream cam(camera[0]);
  std::string id, model;
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  cam >> id >> model >> width >> height >> fx >> fy >> cx >> cy;
  EXPECT_EQ(model, "PINHOLE");
  EXPECT_EQ(width, data.camera.width);
  std::vector<std::string> images;
  for (const std::string& line : Lines(out + "/colmap/images.txt")) {
    if (line[0] != '#') images.push_back(line);
  }
  // Two lines per image; the second (2-D points) is empty.
  ASSERT_EQ(images.size(), 2 * data.frames.size());
  const Eigen::Vector3d point(0.5, 0.0, 1.0);
  for (size_t i = 0; i < data.frames.size(); ++i) {
    std::istringstream in(images[2 * i]);
    int image_id = 0, camera_id = 0;
    double qw, qx, qy, qz, tx, ty, tz;
    std::string name;
    in >> image_id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> camera_id >> name;
    EXPECT_EQ(image_id, static_cast<int>(i) + 1);
    EXPECT_TRUE(images[2 * i + 1].empty());
    EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
    const Eigen::Vector3d p =
        Eigen::Quaterniond(qw, qx, qy, qz) * point + Eigen::Vector3d(tx, ty, tz);
    const auto ours =
        data.camera.ImgFromCam(data.frames[i].world_from_cam.Inverse() * point);
    ASSERT_TRUE(ours.has_value());
    EXPECT_NEAR(fx * p.x() / p.z() + cx, ours->x() + 0.5, 1e-9);
    EXPECT_NEAR(fy * p.y() / p.z() + cy, ours->y() + 0.5, 1e-9);
  }
  EXPECT_EQ(Lines(out + "/colmap/points3D.txt").back(), "# Number of points: 0");
}

// The IMU record goes to EuRoC's imu0 (and Kalibr's imu.yaml); the EuRoC
// ground truth carries its true biases at every frame.
TEST(SequenceWriter, WritesTheImuRecordAndItsBiasesInTheGroundTruth) {
  const Rendered data;
  const std::string out = TempDir("imu");
  SequenceWriter writer({out}, SequenceWriter::Options{}, data.camera);
  for (const RenderedFrame& f : data.frames) {
    writer.AddFrame(f, cv::Mat(), FrameTruth{}, LightingRecord{});
  }
  ImuOptions imu;
  const std::vector<ImuSample> samples = SimulateImu(testing::AtRest, 0.1, imu);
  writer.SetImu(samples, imu);
  writer.Commit(data.scene, "");
  const std::vector<std::string> csv = Lines(out + "/mav0/imu0/data.csv");
  ASSERT_EQ(csv.size(), 1 + samples.size());  // 0 ... 0.1 s at 200 Hz: 21
  EXPECT_EQ(csv.size(), 22u);
  EXPECT_EQ(csv[0].rfind("#timestamp [ns],w_RS_S_x [rad s^-1]", 0), 0u);
  EXPECT_EQ(csv[1].substr(0, 2), "0,");
  EXPECT_TRUE(fs::exists(out + "/mav0/imu0/sensor.yaml"));
  EXPECT_TRUE(fs::exists(out + "/imu.yaml"));
  // Frame i at 0.05 i s: its biases are those of sample 10 i.
  const std::vector<std::string> gt =
      Lines(out + "/mav0/state_groundtruth_estimate0/data.csv");
  ASSERT_EQ(gt.size(), 4u);
  for (size_t i = 0; i < 3; ++i) {
    std::vector<double> v;
    std::istringstream in(gt[1 + i]);
    for (std::string f; std::getline(in, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 17u);
    const ImuSample& s = samples[10 * i];
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(v[11 + a], s.gyro_bias[a], 1e-12) << i;
      EXPECT_NEAR(v[14 + a], s.accel_bias[a], 1e-12) << i;
    }
  }
  EXPECT_NE(samples[20].accel_bias, Eigen::Vector3d::Zero());
}

// An exact IMU's settings for ORB-SLAM3 keep positive densities: it weighs
// IMU terms by 1 / sigma^2 and aborts on zeros.
TEST(SequenceWriter, ExactImuGivesOrbSlam3PositiveNoise) {
  const Rendered data;
  const std::string out = TempDir("exact_imu");
  SequenceWriter writer({out}, SequenceWriter::Options{}, data.camera);
  writer.AddFrame(data.frames[0], cv::Mat(), FrameTruth{}, LightingRecord{});
  ImuOptions imu;
  imu.noise = ImuNoise::None();
  writer.SetImu(SimulateImu(testing::AtRest, 0.05, imu), imu);
  writer.Commit(data.scene, "");
  cv::FileStorage fs(out + "/camera_orbslam3.yaml", cv::FileStorage::READ);
  for (const char* k : {"IMU.NoiseGyro", "IMU.NoiseAcc", "IMU.GyroWalk", "IMU.AccWalk"}) {
    EXPECT_GT(fs[k].real(), 0.0) << k;
  }
}

TEST(SequenceWriter, InterruptedWriteLeavesNothing) {
  const Rendered data;
  const std::string out = TempDir("interrupted");
  {
    SequenceWriter writer({out}, SequenceWriter::Options{}, data.camera);
    writer.AddFrame(data.frames[0], cv::Mat(), FrameTruth{}, LightingRecord{});
    // Destroyed without Commit(), as when a run is interrupted.
  }
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".ptisim_writer_test_interrupted"),
              std::string::npos);
  }
}

TEST(SequenceWriter, RefusesNonEmptyFolderWithoutForce) {
  const Rendered data;
  const std::string out = TempDir("busy");
  fs::create_directories(out);
  std::ofstream(out + "/keep.txt") << "x";
  EXPECT_THROW(SequenceWriter({out}, SequenceWriter::Options{}, data.camera),
               slam::InputError);
  EXPECT_TRUE(fs::exists(out + "/keep.txt"));
}

}  // namespace
}  // namespace ptisim::sim
