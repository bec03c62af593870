#pragma once
// What `ptisim run` and `ptisim slam` share around a slam::System: their SLAM
// options on the command line, the camera clock of realtime mode, the GNSS
// fixes handed over in time, and the segmenters they hand to the semantic
// threads (the simulated network's masks, or the masks stored with a
// sequence).

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "slam/core/gnss.h"
#include "slam/core/output_dir.h"
#include "slam/core/sequence.h"
#include "slam/pipeline/system.h"
#include "slam/semantic/segmenter.h"

namespace ptisim::tools {

// SLAM options common to `run` and `slam`.
struct SlamCommandOptions {
  std::string config;      // SLAM settings YAML, "" = built-in defaults
  std::string vocabulary;  // "" = the shipped vocabulary
  std::string mode;        // "" = the settings' mode
  int frames = 0;          // only the first K frames (0: all)
  std::string out;         // output folder
  bool force = false;      // replace an existing output folder
  bool quiet = false;      // no progress line (tools/ptisim/progress.h)
  // Adds --config, --mode, --vocabulary, --frames, --out, --force, --quiet.
  void AddTo(CLI::App* app);
  // The files read: --config and --vocabulary when given.
  std::vector<std::string> InputPaths() const;
  // The output request of --out and --force, guarding `inputs` and InputPaths().
  slam::OutputRequest Output(std::vector<std::string> inputs) const;
  // The settings with `overrides` (slam.KEY=VALUE) and --mode applied.
  slam::SystemOptions Load(const std::vector<std::string>& overrides) const;
};

// Realtime mode's camera: frames arrive every 1/fps on a clock that runs only
// while the SLAM works or waits (time spent rendering or reading images is
// left out, as a real camera would not wait for it). A frame that arrives
// while tracking is still a whole period behind is dropped; an early one
// waits for its time. In lockstep mode every frame is admitted at once.
class CameraClock {
 public:
  CameraClock(slam::PipelineMode mode, double fps);
  // Call before tracking the frame stamped `t_ns`: false = dropped.
  bool Admit(slam::TimestampNs t_ns);
  // Call after Track() with how long it took.
  void Tracked(double track_wall_ms);
  int dropped() const { return dropped_; }

 private:
  bool realtime_;
  double period_ms_;
  bool started_ = false;
  slam::TimestampNs first_t_ns_ = 0;
  double now_ms_ = 0.0;  // the clock: tracking plus waiting, since the first frame
  int dropped_ = 0;
};

// The drone's GNSS fixes handed to the SLAM in time: each one before the
// first frame after it, as a receiver's would arrive.
class GnssFeed {
 public:
  explicit GnssFeed(std::vector<slam::GnssFix> fixes) : fixes_(std::move(fixes)) {}
  // Gives `system` the fixes at or before `t_ns` it has not had yet.
  void Until(slam::TimestampNs t_ns, slam::System* system);

 private:
  std::vector<slam::GnssFix> fixes_;  // by time
  size_t next_ = 0;
};

// The masks of the simulated network, handed over by the frame loop before
// each frame is tracked and taken by the segmentation thread for keyframes.
class HandedMaskSegmenter : public slam::Segmenter {
 public:
  // The mask of frame `t_ns` (CV_8UC1, nonzero = insulator).
  void Offer(slam::TimestampNs t_ns, cv::Mat mask);
  cv::Mat Segment(const slam::SegmentationInput& input) override;

 private:
  std::mutex mutex_;
  std::map<slam::TimestampNs, cv::Mat> masks_;
};

// The masks stored with a sequence (segmentation/<t_ns>.png). A mask that
// cannot be read is remembered (the run then fails without output) and
// replaced by an empty one, so the thread never throws.
class SequenceMaskSegmenter : public slam::Segmenter {
 public:
  explicit SequenceMaskSegmenter(const slam::Sequence& sequence);
  cv::Mat Segment(const slam::SegmentationInput& input) override;
  // Throws the first read error, if any (call after System::Finish).
  void ThrowIfFailed() const;

 private:
  std::map<slam::TimestampNs, std::string> paths_;
  mutable std::mutex mutex_;
  std::string error_;
};

}  // namespace ptisim::tools
