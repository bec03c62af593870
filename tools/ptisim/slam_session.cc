#include "tools/ptisim/slam_session.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "slam/core/error.h"
#include "slam/core/image_io.h"
#include "slam/pipeline/system_options_io.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {

void SlamCommandOptions::AddTo(CLI::App* app) {
  app->add_option("--config", config,
                  "SLAM settings YAML (default: built-in, as scenes/slam/pti_slam.yaml)");
  AddModeFlag(app, &mode);
  app->add_option("--vocabulary", vocabulary,
                  "vocabulary file (default: the shipped one)");
  app->add_option("--frames", frames, "only the first K frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--out", out, "output folder")->required();
  app->add_flag("--force", force, "replace an existing output folder");
  app->add_flag("--quiet", quiet, "no progress line");
}

std::vector<std::string> SlamCommandOptions::InputPaths() const {
  std::vector<std::string> paths;
  if (!config.empty()) paths.push_back(ResolveDataPath(config));
  if (!vocabulary.empty()) paths.push_back(vocabulary);
  return paths;
}

slam::OutputRequest SlamCommandOptions::Output(std::vector<std::string> inputs) const {
  for (std::string& path : InputPaths()) inputs.push_back(std::move(path));
  return {out, force, std::move(inputs)};
}

slam::SystemOptions SlamCommandOptions::Load(
    const std::vector<std::string>& overrides) const {
  slam::SystemOptions options = slam::LoadSystemOptions(
      config.empty() ? "" : ResolveDataPath(config), ParseOverrides(overrides));
  if (!mode.empty()) options.mode = slam::ParsePipelineMode(mode);
  return options;
}

CameraClock::CameraClock(slam::PipelineMode mode, double fps)
    : realtime_(mode == slam::PipelineMode::kRealtime),
      period_ms_(1000.0 / std::max(fps, 1e-3)) {}

bool CameraClock::Admit(slam::TimestampNs t_ns) {
  if (!realtime_) return true;
  if (!started_) {
    started_ = true;
    first_t_ns_ = t_ns;
  }
  const double arrival_ms = static_cast<double>(t_ns - first_t_ns_) * 1e-6;
  if (now_ms_ > arrival_ms + period_ms_) {
    ++dropped_;
    return false;
  }
  if (now_ms_ < arrival_ms) {
    std::this_thread::sleep_for(
        std::chrono::duration<double, std::milli>(arrival_ms - now_ms_));
    now_ms_ = arrival_ms;
  }
  return true;
}

void CameraClock::Tracked(double track_wall_ms) {
  if (realtime_) now_ms_ += track_wall_ms;
}

void GnssFeed::Until(slam::TimestampNs t_ns, slam::System* system) {
  for (; next_ < fixes_.size() && fixes_[next_].t_ns <= t_ns; ++next_)
    system->AddGnss(fixes_[next_]);
}

void HandedMaskSegmenter::Offer(slam::TimestampNs t_ns, cv::Mat mask) {
  std::lock_guard<std::mutex> lock(mutex_);
  masks_[t_ns] = std::move(mask);
  // Keyframes are a small share of the frames: keep a bounded backlog.
  while (masks_.size() > 256) masks_.erase(masks_.begin());
}

cv::Mat HandedMaskSegmenter::Segment(const slam::SegmentationInput& input) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = masks_.find(input.t_ns);
  cv::Mat mask =
      it != masks_.end() ? it->second : cv::Mat::zeros(input.gray.size(), CV_8UC1);
  masks_.erase(masks_.begin(),
               it == masks_.end() ? masks_.lower_bound(input.t_ns) : std::next(it));
  return mask;
}

SequenceMaskSegmenter::SequenceMaskSegmenter(const slam::Sequence& sequence) {
  for (const slam::SequenceFrame& f : sequence.frames) {
    if (f.segmentation_path.empty()) continue;
    if (!std::filesystem::exists(f.segmentation_path)) {
      throw slam::InputError(
          slam::InputLocation{f.segmentation_path, 0, 0, "segmentation"},
          "the frame's segmentation mask is missing");
    }
    paths_[f.t_ns] = f.segmentation_path;
  }
}

cv::Mat SequenceMaskSegmenter::Segment(const slam::SegmentationInput& input) {
  const auto it = paths_.find(input.t_ns);
  if (it == paths_.end()) return cv::Mat::zeros(input.gray.size(), CV_8UC1);
  try {
    // The size is checked from the header, before a wrong mask is decoded.
    return slam::ReadImage(it->second, slam::ReadMode::kGray8,
                           slam::ImageShape{input.gray.cols, input.gray.rows, CV_8U});
  } catch (const slam::InputError& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) error_ = e.what();
    return cv::Mat::zeros(input.gray.size(), CV_8UC1);
  }
}

void SequenceMaskSegmenter::ThrowIfFailed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty()) throw slam::InputError(error_);
}

}  // namespace ptisim::tools
