#include "sim/dataset/sequence_writer.h"

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "sim/dataset/objects_csv.h"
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
  if (options_.tum) folders.insert(folders.end(), {"rgb", "depth"});
  if (options_.euroc) {
    folders.insert(folders.end(), {"mav0/cam0/data", "mav0/state_groundtruth_estimate0"});
  }
  for (const std::string& f : folders) fs::create_directories(dir_.Path(f));
}

std::string SequenceWriter::FrameName(slam::TimestampNs t_ns) const {
  char buf[64];
  if (options_.tum) {
    // TUM names frames by their timestamp in seconds.
    std::snprintf(buf, sizeof(buf), "%.6f.png", slam::NsToSeconds(t_ns));
  } else {
    std::snprintf(buf, sizeof(buf), "%lld.png", static_cast<long long>(t_ns));
  }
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
        dir_.Path("mav0/cam0/data/" + std::to_string(frame.t_ns) + ".png");
    // Same bytes in both layouts: a hard link when possible.
    std::error_code ec;
    if (!rgb_path.empty()) fs::create_hard_link(rgb_path, euroc_path, ec);
    if (rgb_path.empty() || ec) slam::WriteImage(euroc_path, frame.rgb);
  }
  // Masks are named by the nanosecond timestamp in every layout.
  const std::string mask_name = std::to_string(frame.t_ns) + ".png";
  slam::WriteImage(dir_.Path("masks/" + mask_name), frame.instance);
  if (!segmentation.empty()) {
    slam::WriteImage(dir_.Path("segmentation/" + mask_name), segmentation);
  }
  poses_.push_back({frame.t_ns, frame.world_from_cam});
  truths_.push_back(truth);
  lighting_.push_back(lighting);
}

void SequenceWriter::WriteIndexFiles() const {
  slam::WriteOrbSlamCameraYaml(dir_.Path("camera.yaml"), camera_, options_.fps);
  if (options_.tum) {
    std::string rgb = "# color images\n# timestamp filename\n";
    std::string depth =
        "# depth maps (16-bit, 5000 per metre, 0 = none)\n# timestamp filename\n";
    for (const slam::StampedPose& p : poses_) {
      const std::string t = slam::FormatTumTimestamp(p.t_ns);
      rgb += t + " rgb/" + FrameName(p.t_ns) + "\n";
      depth += t + " depth/" + FrameName(p.t_ns) + "\n";
    }
    slam::WriteTextFile(dir_.Path("rgb.txt"), rgb);
    slam::WriteTextFile(dir_.Path("depth.txt"), depth);
    slam::WriteTumTrajectory(
        dir_.Path("groundtruth.txt"), poses_,
        "ground truth: timestamp tx ty tz qx qy qz qw (world_from_cam, ENU m)");
  }
  if (options_.euroc) {
    std::string cam = "#timestamp [ns],filename\n";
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
      cam += std::to_string(p.t_ns) + "," + std::to_string(p.t_ns) + ".png\n";
      const Eigen::Quaterniond& q = p.world_from_cam.rotation;
      const Eigen::Vector3d& t = p.world_from_cam.translation;
      const Eigen::Vector3d& v = truths_[i].velocity_mps;
      // Body = camera (T_BS identity); no IMU, so biases are zero.
      std::snprintf(
          line, sizeof(line),
          "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,0,0,0,0,0,0\n",
          static_cast<long long>(p.t_ns), t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z(),
          v.x(), v.y(), v.z());
      gt += line;
    }
    slam::WriteTextFile(dir_.Path("mav0/cam0/data.csv"), cam);
    slam::WriteEurocSensorYaml(dir_.Path("mav0/cam0/sensor.yaml"), camera_, options_.fps);
    slam::WriteTextFile(dir_.Path("mav0/state_groundtruth_estimate0/data.csv"), gt);
  }
  slam::WriteTextFile(dir_.Path("lighting.csv"), LightingCsv(lighting_));
}

void SequenceWriter::Commit(const Scene& scene, const std::string& manifest_json) {
  WriteIndexFiles();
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
  manifest["scene"] = scene.name;
  manifest["configuration"] =
      nlohmann::json::parse(manifest_json.empty() ? "{}" : manifest_json);
  slam::WriteTextFile(dir_.Path("manifest.json"), slam::JsonText(manifest));
  dir_.Commit();
}

}  // namespace ptisim::sim
