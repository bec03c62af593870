#include "sim/dataset/sequence_writer.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "sim/render/renderer.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/core/sequence.h"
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
    const cv::Mat mask = slam::ReadImage(out + "/masks/" + std::to_string(gt[i].t_ns) + ".png");
    EXPECT_EQ(mask.at<uint16_t>(y, x), 3);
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
