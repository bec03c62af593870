#include "sim/dataset/sequence_writer.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "sim/dataset/objects_csv.h"
#include "slam/core/check.h"
#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/core/json_text.h"
#include "slam/core/random.h"
#include "slam/core/text_file.h"

namespace fs = std::filesystem;

namespace ptisim::sim {

SequenceWriter::SequenceWriter(const slam::OutputRequest& out, const Options& options,
                               const slam::Camera& camera)
    : options_(options), camera_(camera), dir_(out) {
  std::vector<std::string> folders = {"masks", "segmentation"};
  if (options_.tum || options_.euroc) folders.push_back("colmap");
  if (options_.tum) folders.insert(folders.end(), {"rgb", "depth"});
  if (options_.euroc) {
    folders.insert(folders.end(), {"mav0/cam0/data", "mav0/state_groundtruth_estimate0"});
  }
  for (const std::string& f : folders) fs::create_directories(dir_.Path(f));
  if (options_.rosbag) {
    rosbag_ = std::make_unique<RosbagWriter>(dir_.Path("sequence.bag"), camera_,
                                             options_.clock_origin_ns);
  }
}

SequenceWriter::~SequenceWriter() = default;

namespace {

// EuRoC's image name of a frame: its nanosecond timestamp, 19 digits.
std::string EurocName(slam::TimestampNs t_ns) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%019lld", static_cast<long long>(t_ns));
  return buf;
}

// A TUM index file: three comment lines, as TUM's own files have and ORB-SLAM's
// mono_tum skips, then "t folder/name" per entry.
std::string TumIndex(const std::string& what, const std::vector<std::string>& lines) {
  std::string text = "# " + what + "\n# written by PTI-Sim\n# timestamp filename\n";
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

}  // namespace

std::string SequenceWriter::FrameName(slam::TimestampNs t_ns) const {
  if (!options_.tum) return EurocName(t_ns) + ".png";
  // TUM names frames by their timestamp in seconds; six whole digits (11.5
  // days) keep the width fixed.
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%013.6f.png", slam::NsToSeconds(t_ns));
  return buf;
}

void SequenceWriter::AddFrame(const RenderedFrame& frame, const cv::Mat& segmentation,
                              const FrameTruth& truth, const LightingRecord& lighting) {
  const std::string name = FrameName(frame.t_ns);
  std::string rgb_path;
  if (options_.tum) {
    rgb_path = dir_.Path("rgb/" + name);
    slam::WriteImage(rgb_path, frame.rgb);
    slam::WriteDepthPng16(dir_.Path("depth/" + name), frame.depth);
  }
  if (options_.euroc) {
    const std::string euroc_path =
        dir_.Path("mav0/cam0/data/" + EurocName(frame.t_ns) + ".png");
    // Same bytes in both layouts: a hard link when possible.
    std::error_code ec;
    if (!rgb_path.empty()) fs::create_hard_link(rgb_path, euroc_path, ec);
    if (rgb_path.empty() || ec) slam::WriteImage(euroc_path, frame.rgb);
  }
  if (rosbag_) rosbag_->AddFrame(frame.t_ns, frame.rgb, frame.world_from_cam);
  slam::WriteImage(dir_.Path("masks/" + name), frame.instance);
  if (!segmentation.empty())
    slam::WriteImage(dir_.Path("segmentation/" + name), segmentation);
  poses_.push_back({frame.t_ns, frame.world_from_cam});
  has_segmentation_.push_back(!segmentation.empty());
  truths_.push_back(truth);
  lighting_.push_back(lighting);
}

void SequenceWriter::WriteIndexFiles() const {
  slam::WriteOrbSlamCameraYaml(dir_.Path("camera.yaml"), camera_, options_.fps,
                               options_.orb);
  // ORB-SLAM3 weighs IMU terms by 1 / sigma^2: the zero densities of an
  // exact IMU (--imu-noise none) make it abort (NaN rotations), so each
  // density is written at least at a floor 1 % of the MEMS default.
  const ImuNoise& noise = imu_options_.noise;
  const ImuNoise mems;
  const auto floored = [](double v, double typical) {
    return std::max(v, 0.01 * typical);
  };
  slam::OrbSlamImuSettings imu;
  imu.noise_gyro = floored(noise.gyro_noise_density, mems.gyro_noise_density);
  imu.noise_acc = floored(noise.accel_noise_density, mems.accel_noise_density);
  imu.gyro_walk = floored(noise.gyro_random_walk, mems.gyro_random_walk);
  imu.acc_walk = floored(noise.accel_random_walk, mems.accel_random_walk);
  imu.frequency = imu_options_.rate_hz;
  imu.imu_from_cam = imu_options_.imu_from_cam;
  slam::WriteOrbSlam3CameraYaml(dir_.Path("camera_orbslam3.yaml"), camera_, options_.fps,
                                options_.orb, imu_.empty() ? nullptr : &imu);
  // Masks and segmentation have index files in every layout.
  std::vector<std::string> masks, segmentation;
  for (size_t i = 0; i < poses_.size(); ++i) {
    const std::string t = slam::FormatTumTimestamp(poses_[i].t_ns);
    const std::string name = FrameName(poses_[i].t_ns);
    masks.push_back(t + " masks/" + name);
    if (has_segmentation_[i]) segmentation.push_back(t + " segmentation/" + name);
  }
  slam::WriteTextFile(dir_.Path("masks.txt"),
                      TumIndex("instance masks (16-bit, 0 = sky)", masks));
  slam::WriteTextFile(dir_.Path("segmentation.txt"),
                      TumIndex("segmentation (8-bit, 1 = insulator)", segmentation));
  if (options_.tum) {
    std::vector<std::string> rgb, depth;
    for (const slam::StampedPose& p : poses_) {
      const std::string t = slam::FormatTumTimestamp(p.t_ns);
      rgb.push_back(t + " rgb/" + FrameName(p.t_ns));
      depth.push_back(t + " depth/" + FrameName(p.t_ns));
    }
    slam::WriteTextFile(dir_.Path("rgb.txt"), TumIndex("color images", rgb));
    slam::WriteTextFile(dir_.Path("depth.txt"),
                        TumIndex("depth maps (16-bit, 5000 per metre, 0 = none)", depth));
    slam::WriteTumTrajectory(
        dir_.Path("groundtruth.txt"), poses_,
        "ground truth: timestamp tx ty tz qx qy qz qw (world_from_cam, ENU m)");
  }
  if (options_.euroc) {
    std::string cam = "#timestamp [ns],filename\n";
    std::string times;  // ORB-SLAM's mono_euroc: one image name stem per line
    std::string gt =
        "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
        "q_RS_y [], "
        "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x "
        "[rad s^-1], "
        "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y "
        "[m s^-2], "
        "b_a_RS_S_z [m s^-2]\n";
    char line[512];
    for (size_t i = 0; i < poses_.size(); ++i) {
      const slam::StampedPose& p = poses_[i];
      const std::string stem = EurocName(p.t_ns);
      cam += stem + "," + stem + ".png\n";
      times += stem + "\n";
      const Eigen::Quaterniond& q = p.world_from_cam.rotation;
      const Eigen::Vector3d& t = p.world_from_cam.translation;
      const Eigen::Vector3d& v = truths_[i].velocity_mps;
      // Body = camera (T_BS identity); the biases are the IMU's at the frame
      // (the last sample at or before it), zero without an IMU.
      const ImuSample bias = BiasAt(p.t_ns);
      const Eigen::Vector3d& bw = bias.gyro_bias;
      const Eigen::Vector3d& ba = bias.accel_bias;
      std::snprintf(
          line, sizeof(line),
          "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9g,%.9g,%.9g,"
          "%.9g,%.9g,%.9g\n",
          static_cast<long long>(p.t_ns), t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(),
          v.x(), v.y(), v.z(), bw.x(), bw.y(), bw.z(), ba.x(), ba.y(), ba.z());
      gt += line;
    }
    slam::WriteTextFile(dir_.Path("mav0/cam0/data.csv"), cam);
    slam::WriteTextFile(dir_.Path("timestamps.txt"), times);
    slam::WriteEurocSensorYaml(dir_.Path("mav0/cam0/sensor.yaml"), camera_, options_.fps);
    slam::WriteTextFile(dir_.Path("mav0/state_groundtruth_estimate0/data.csv"), gt);
  }
  slam::WriteTextFile(dir_.Path("lighting.csv"), LightingCsv(lighting_));
}

void SequenceWriter::SetImu(std::vector<ImuSample> samples, const ImuOptions& options) {
  // cam0's T_BS and the EuRoC ground truth are written for an IMU at the
  // camera (body = camera = IMU); another mounting would need both moved.
  PTISIM_CHECK(
      options.imu_from_cam.translation.isZero() &&
      options.imu_from_cam.rotation.angularDistance(Eigen::Quaterniond::Identity()) == 0)
      << "the sequence writer takes an IMU mounted at the camera";
  imu_ = std::move(samples);
  imu_options_ = options;
}

ImuSample SequenceWriter::BiasAt(slam::TimestampNs t_ns) const {
  const auto after = std::upper_bound(
      imu_.begin(), imu_.end(), t_ns,
      [](slam::TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
  return after == imu_.begin() ? ImuSample{} : *(after - 1);
}

void SequenceWriter::SetGnss(std::vector<GnssFix> fixes, const GnssOptions& options) {
  gnss_ = std::move(fixes);
  gnss_options_ = options;
}

void SequenceWriter::WriteImu() const {
  if (imu_.empty()) return;
  if (options_.euroc) {
    fs::create_directories(dir_.Path("mav0/imu0"));
    slam::WriteTextFile(dir_.Path("mav0/imu0/data.csv"), ImuCsv(imu_));
    slam::WriteTextFile(dir_.Path("mav0/imu0/sensor.yaml"),
                        EurocImuSensorYaml(imu_options_));
  } else {
    slam::WriteTextFile(dir_.Path("imu.csv"), ImuCsv(imu_));
  }
  slam::WriteTextFile(dir_.Path("imu.yaml"), KalibrImuYaml(imu_options_));
}

void SequenceWriter::WriteColmapModel() const {
  if (!options_.tum && !options_.euroc) return;  // a bag alone: no image files
  // COLMAP puts the centre of pixel (0, 0) at (0.5, 0.5); ours is at (0, 0).
  const slam::Camera& c = camera_;
  char line[512];
  const bool distorted = c.k1 != 0 || c.k2 != 0 || c.p1 != 0 || c.p2 != 0;
  if (c.k3 != 0) {
    std::snprintf(line, sizeof(line),
                  "1 FULL_OPENCV %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
                  "%.17g 0 0 0\n",
                  c.width, c.height, c.fx, c.fy, c.cx + 0.5, c.cy + 0.5, c.k1, c.k2, c.p1,
                  c.p2, c.k3);
  } else if (distorted) {
    std::snprintf(line, sizeof(line),
                  "1 OPENCV %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  c.width, c.height, c.fx, c.fy, c.cx + 0.5, c.cy + 0.5, c.k1, c.k2, c.p1,
                  c.p2);
  } else {
    std::snprintf(line, sizeof(line), "1 PINHOLE %d %d %.17g %.17g %.17g %.17g\n",
                  c.width, c.height, c.fx, c.fy, c.cx + 0.5, c.cy + 0.5);
  }
  slam::WriteTextFile(dir_.Path("colmap/cameras.txt"),
                      "# Camera list with one line of data per camera:\n"
                      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
                      "# Number of cameras: 1\n" +
                          std::string(line));
  std::string images =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "# Number of images: " +
      std::to_string(poses_.size()) +
      ", poses are the ground truth; names are relative to the sequence folder\n";
  for (size_t i = 0; i < poses_.size(); ++i) {
    // COLMAP's pose is cam_from_world.
    const slam::Rigid3d cam_from_world = poses_[i].world_from_cam.Inverse();
    const Eigen::Quaterniond& q = cam_from_world.rotation;
    const Eigen::Vector3d& t = cam_from_world.translation;
    const std::string name =
        (options_.tum ? "rgb/" : "mav0/cam0/data/") + FrameName(poses_[i].t_ns);
    std::snprintf(line, sizeof(line),
                  "%zu %.17g %.17g %.17g %.17g %.17g %.17g %.17g 1 %s\n\n", i + 1, q.w(),
                  q.x(), q.y(), q.z(), t.x(), t.y(), t.z(), name.c_str());
    images += line;
  }
  slam::WriteTextFile(dir_.Path("colmap/images.txt"), images);
  slam::WriteTextFile(dir_.Path("colmap/points3D.txt"),
                      "# 3D point list: empty (poses only; triangulate with COLMAP's\n"
                      "# point_triangulator)\n# Number of points: 0\n");
}

void SequenceWriter::Commit(const Scene& scene, const std::string& manifest_json) {
  WriteIndexFiles();
  WriteColmapModel();
  WriteImu();
  if (!gnss_.empty()) slam::WriteTextFile(dir_.Path("gnss.csv"), slam::GnssCsv(gnss_));
  if (rosbag_) {
    rosbag_->AddImu(imu_, imu_options_);
    rosbag_->AddGnss(gnss_);
    rosbag_->Close();
  }
  slam::WriteTextFile(dir_.Path("objects.csv"), ObjectsCsv(scene));
  slam::WriteTextFile(dir_.Path("survey.csv"),
                      SurveyCsv(scene, options_.survey_sigma_m, options_.seed));
  nlohmann::json manifest;
  manifest["generator"] = "ptisim 0.1.0";
  manifest["frames"] = poses_.size();
  manifest["fps"] = options_.fps;
  manifest["layouts"] = nlohmann::json::array();
  if (options_.tum) manifest["layouts"].push_back("tum");
  if (options_.euroc) manifest["layouts"].push_back("euroc");
  if (options_.rosbag) {
    manifest["layouts"].push_back("rosbag");
    manifest["rosbag_clock_origin_ns"] = options_.clock_origin_ns;
  }
  if (!imu_.empty()) {
    manifest["imu"] = {
        {"rate_hz", imu_options_.rate_hz},
        {"samples", imu_.size()},
        {"gyroscope_noise_density", imu_options_.noise.gyro_noise_density},
        {"gyroscope_random_walk", imu_options_.noise.gyro_random_walk},
        {"accelerometer_noise_density", imu_options_.noise.accel_noise_density},
        {"accelerometer_random_walk", imu_options_.noise.accel_random_walk}};
  }
  manifest["scene"] = scene.name;
  if (!gnss_.empty()) {
    manifest["gnss"] = {{"profile", gnss_options_.profile.name},
                        {"rate_hz", gnss_options_.rate_hz},
                        {"fixes", gnss_.size()},
                        {"antenna_above_camera_m", gnss_options_.antenna_above_camera_m}};
  }
  manifest["configuration"] =
      nlohmann::json::parse(manifest_json.empty() ? "{}" : manifest_json);
  slam::WriteTextFile(dir_.Path("manifest.json"), slam::JsonText(manifest));
  dir_.Commit();
}

}  // namespace ptisim::sim
