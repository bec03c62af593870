#pragma once
// Writes a rendered sequence with its ground truth in layouts that other
// SLAM systems and evaluators read unchanged: TUM RGB-D and/or EuRoC/ASL,
// plus PTI-Sim's own files (masks, segmentation, objects, survey, lighting,
// manifest). Everything goes into a staging folder that Commit() renames into
// place, so an interrupted run leaves no half-dataset under the final name.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/dataset/rosbag_writer.h"
#include "sim/lighting/lighting_record.h"
#include "sim/render/frame.h"
#include "sim/scene/scene.h"
#include "sim/sensors/gnss.h"
#include "sim/sensors/imu.h"
#include "slam/core/camera.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/frontend/orb_extractor.h"

namespace ptisim::sim {

// Per-frame motion facts for the EuRoC ground truth (velocity) and
// trajectory files.
struct FrameTruth {
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();            // world frame
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // world frame
};

class SequenceWriter {
 public:
  struct Options {
    bool tum =
        true;  // TUM RGB-D layout (rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt)
    bool euroc = true;  // EuRoC/ASL layout (mav0/cam0, mav0/state_groundtruth_estimate0)
    bool rosbag = false;  // a ROS 1 bag, sequence.bag (rosbag_writer.h)
    // The bag's clock at t = 0 (ROS time cannot be 0): the flight's UTC start, ns.
    slam::TimestampNs clock_origin_ns = 0;
    double fps = 20.0;  // camera rate, written to camera.yaml and sensor.yaml
    double survey_sigma_m = 0.02;  // survey error (per axis, metres) of survey.csv
    uint64_t seed = 1;             // survey error draw
    // ORBextractor.* of the ORB-SLAM settings files: PTI-SLAM's extractor.
    slam::OrbSlamExtractorSettings orb =
        slam::OrbExtractor::Options{}.AsOrbSlamSettings();
  };

  // Refuses an output folder that may not be replaced (see
  // slam::CheckReplaceableFolder) with slam::InputError.
  SequenceWriter(const slam::OutputRequest& out, const Options& options,
                 const slam::Camera& camera);
  ~SequenceWriter();

  // Writes one frame: images, depth, masks, segmentation (empty Mat: none),
  // and remembers its pose, motion and lighting record (written to
  // lighting.csv as given: its image fractions set by the caller, e.g. with
  // RecordImageFractions) for the index files.
  void AddFrame(const RenderedFrame& frame, const cv::Mat& segmentation,
                const FrameTruth& truth, const LightingRecord& lighting);
  // The IMU record of the flight, written by Commit: mav0/imu0/data.csv and
  // sensor.yaml with the EuRoC layout (imu.csv alone otherwise), Kalibr's
  // imu.yaml, and the true biases in the EuRoC ground truth.
  void SetImu(std::vector<ImuSample> samples, const ImuOptions& options);
  // The GNSS receiver's fixes, written by Commit as gnss.csv (none: no file).
  void SetGnss(std::vector<GnssFix> fixes, const GnssOptions& options);
  // Writes the index files, objects.csv, survey.csv, lighting.csv and
  // manifest.json (with `manifest_json`, the resolved configuration as JSON
  // text), then moves the folder into place.
  void Commit(const Scene& scene, const std::string& manifest_json);

  int frames_written() const { return static_cast<int>(poses_.size()); }
  // Where files go now (the staging folder).
  std::string staging() const { return dir_.staging(); }

 private:
  // File name of a frame's image, mask and segmentation: fixed width, so that
  // names sort in time order (TUM: seconds; EuRoC alone: nanoseconds).
  std::string FrameName(slam::TimestampNs t_ns) const;
  void WriteIndexFiles() const;
  void WriteColmapModel() const;
  void WriteImu() const;
  // The IMU sample holding the biases at t_ns (zero biases without an IMU).
  ImuSample BiasAt(slam::TimestampNs t_ns) const;
  void WriteObjects(const Scene& scene) const;

  Options options_;
  slam::Camera camera_;
  slam::StagedOutputDir dir_;
  std::vector<slam::StampedPose> poses_;
  std::vector<bool> has_segmentation_;
  std::vector<FrameTruth> truths_;
  std::vector<LightingRecord> lighting_;
  std::vector<ImuSample> imu_;
  ImuOptions imu_options_;
  std::vector<GnssFix> gnss_;
  std::unique_ptr<RosbagWriter> rosbag_;
  GnssOptions gnss_options_;
};

}  // namespace ptisim::sim
