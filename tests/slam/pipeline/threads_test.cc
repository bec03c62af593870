// slam::System's five threads on a synthetic flight rendered without sim/
// (tests/slam/testing): in realtime mode tracking, local mapping, loop
// closing, segmentation and semantic positioning run free - what the
// ThreadSanitizer pass of tools/test watches - and every keyframe must still
// come through each stage once; lockstep runs must be bit-identical.

#include <cstdio>
#include <map>
#include <memory>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "slam/bow/vocabulary.h"
#include "slam/eval/trajectory_error.h"
#include "slam/pipeline/system.h"
#include "tests/slam/testing/textured_world.h"
#include "tests/slam/testing/trajectory_expect.h"

namespace ptisim::slam {
namespace {

// 9 s of a 40 degree arc (2.4 m) at 20 Hz, 320 x 240.
struct Flight {
  Camera camera;
  synthetic::TexturedWorld world{synthetic::TexturedWorld::Options{}};
  std::vector<StampedPose> truth;
  std::vector<cv::Mat> gray;
};

const Flight& TheFlight() {
  static const Flight flight = [] {
    // OpenCV's own thread pool is not instrumented: under TSan its internal
    // synchronisation would show as races. Serial OpenCV everywhere.
    cv::setNumThreads(0);
    Flight f;
    f.camera.width = 320;
    f.camera.height = 240;
    f.camera.fx = f.camera.fy = 260.0;
    f.camera.cx = 159.5;
    f.camera.cy = 119.5;
    f.world = synthetic::InspectionScene(7);
    f.truth = synthetic::ArcTrajectory(synthetic::ArcOptions{});
    const Stopwatch clock;
    for (const StampedPose& pose : f.truth)
      f.gray.push_back(f.world.RenderGray(f.camera, pose.world_from_cam));
    std::printf("rendered %zu frames in %.1f s\n", f.gray.size(),
                clock.ElapsedMs() * 1e-3);
    return f;
  }();
  return flight;
}

std::shared_ptr<const Vocabulary> TheVocabulary() {
  static const auto vocabulary = std::make_shared<const Vocabulary>(
      Vocabulary::Load("assets/vocabulary/orb_vocabulary.bin"));
  return vocabulary;
}

// The perfect network: the insulator's exact mask, ray cast at the true pose
// of the requested timestamp. Records what it was asked, in call order.
class TruthSegmenter : public Segmenter {
 public:
  explicit TruthSegmenter(const Flight& flight) : flight_(flight) {
    for (const StampedPose& pose : flight.truth)
      pose_of_[pose.t_ns] = pose.world_from_cam;
  }
  cv::Mat Segment(const SegmentationInput& input) override {
    requested_t_ns_.push_back(input.t_ns);
    const auto it = pose_of_.find(input.t_ns);
    if (it == pose_of_.end()) {
      ADD_FAILURE() << "segmenter asked for unknown t_ns " << input.t_ns;
      return cv::Mat::zeros(input.gray.size(), CV_8UC1);
    }
    return flight_.world.RenderMask(flight_.camera, it->second,
                                    synthetic::kInsulatorLabel);
  }
  // Timestamps segmented; read after System::Finish() joined the thread.
  const std::vector<TimestampNs>& requested_t_ns() const { return requested_t_ns_; }

 private:
  const Flight& flight_;
  std::map<TimestampNs, Rigid3d> pose_of_;
  std::vector<TimestampNs> requested_t_ns_;
};

struct SlamRun {
  std::unique_ptr<System> system;
  std::shared_ptr<TruthSegmenter> segmenter;
  int keyframes_created = 0;  // over all Track() results
  int first_tracked = -1;     // frame index, -1: never initialised
};

SlamRun RunSlam(PipelineMode mode, size_t frames) {
  const Flight& flight = TheFlight();
  SystemOptions options;
  options.mode = mode;
  // Batches of 5 window keyframes (default 10): the window takes a keyframe
  // per min_baseline_x_depth of travel, and this short flight should close
  // several batches.
  options.semantic.window = 5;
  // At 320 px one pixel is twice the angle of the paper's 640 px, and five
  // keyframes span a short baseline: the 0.3 % depth-std bar keeps nothing.
  options.semantic.depth.final_sigma_x_depth = 0.02;
  SlamRun run;
  run.segmenter = std::make_shared<TruthSegmenter>(flight);
  run.system = std::make_unique<System>(flight.camera, options, TheVocabulary(),
                                        run.segmenter, std::nullopt);
  for (size_t k = 0; k < std::min(frames, flight.gray.size()); ++k) {
    const TrackResult r = run.system->Track(flight.gray[k], flight.truth[k].t_ns);
    run.keyframes_created += static_cast<int>(r.new_keyframes.size());
    if (run.first_tracked < 0 && r.state == TrackingState::kOk)
      run.first_tracked = static_cast<int>(k);
  }
  run.system->Finish();
  return run;
}

int TrackedFrames(const System& system) {
  int tracked = 0;
  for (const FrameRecord& f : system.frames()) tracked += f.state == TrackingState::kOk;
  return tracked;
}

// Every keyframe went through every stage once, in order (nothing left in a
// queue when Finish() returned).
void ExpectEveryKeyframeThroughEveryStage(const SlamRun& run) {
  const SystemStats stats = run.system->Stats();
  EXPECT_EQ(static_cast<int>(stats.mapping_ms.size()), run.keyframes_created);
  EXPECT_EQ(static_cast<int>(stats.loop_ms.size()), run.keyframes_created);
  const std::vector<TimestampNs>& segmented = run.segmenter->requested_t_ns();
  EXPECT_EQ(static_cast<int>(segmented.size()) + stats.semantic_dropped,
            run.keyframes_created);
  // Keyframe order. Non-strict: System::Track hands both keyframes of the
  // initial map to segmentation with the stamp (and image) of its own frame.
  for (size_t i = 1; i < segmented.size(); ++i) EXPECT_LE(segmented[i - 1], segmented[i]);
  const SemanticSnapshot semantic = run.system->Semantic();
  EXPECT_EQ(semantic.segmentation_ms.size(), segmented.size());
}

TEST(SystemThreads, RealtimeRunTracksMapsAndPositions) {
  const Flight& flight = TheFlight();
  const SlamRun run = RunSlam(PipelineMode::kRealtime, flight.gray.size());
  const System& system = *run.system;
  ASSERT_GE(run.first_tracked, 0) << "never initialised";
  EXPECT_LT(run.first_tracked, 60);
  const int tracked = TrackedFrames(system);
  const int after_init = static_cast<int>(flight.gray.size()) - run.first_tracked;
  EXPECT_GE(tracked, 0.9 * after_init) << tracked << " of " << after_init;
  const SystemStats stats = system.Stats();
  const SemanticSnapshot semantic = system.Semantic();
  int positioned = 0;
  for (const BatchRecord& b : semantic.batches)
    for (const BatchObjectRecord& o : b.objects) positioned += o.weight > 0;
  const AteResult ate =
      ComputeAte(system.FrameTrajectory(), flight.truth, Alignment::kSim3);
  std::printf(
      "realtime: first tracked %d, %d/%zu tracked, %d keyframes created, %d in map, "
      "%d points, %zu segmented, %d dropped, %zu batches, %d positioned, %zu objects, "
      "ATE RMSE %.4f m\n",
      run.first_tracked, tracked, flight.gray.size(), run.keyframes_created,
      stats.keyframes, stats.points, run.segmenter->requested_t_ns().size(),
      stats.semantic_dropped, semantic.batches.size(), positioned,
      semantic.objects.size(), ate.resultant.rmse);
  EXPECT_EQ(stats.resets, 0);
  EXPECT_GE(stats.keyframes, 8);
  EXPECT_GT(stats.points, 300);
  ExpectEveryKeyframeThroughEveryStage(run);
  ASSERT_FALSE(semantic.batches.empty());
  EXPECT_GT(positioned, 0) << "no batch positioned the insulator";
  ASSERT_TRUE(ate.ok()) << ate.failure;
  EXPECT_LT(ate.resultant.rmse, 0.05) << "ATE RMSE " << ate.resultant.rmse << " m";
  // The mapped insulator, brought into the truth frame by the trajectory's
  // Sim(3): its centroid is that of the visible faces, within half the box's
  // 0.25 m depth of its centre, plus mapping error.
  ASSERT_FALSE(semantic.objects.empty());
  const Eigen::Vector3d centroid =
      ate.truth_from_estimate * semantic.objects.front().object.centroid_world;
  const double error_m = (centroid - synthetic::InsulatorCentreM()).norm();
  std::printf("realtime: insulator centroid off its box centre by %.3f m\n", error_m);
  EXPECT_LT(error_m, 0.2);
}

TEST(SystemThreads, LockstepRunsAreBitIdentical) {
  const size_t frames = 120;
  const SlamRun a = RunSlam(PipelineMode::kLockstep, frames);
  const SlamRun b = RunSlam(PipelineMode::kLockstep, frames);
  ExpectEveryKeyframeThroughEveryStage(a);
  EXPECT_EQ(a.system->Stats().semantic_dropped, 0);  // lockstep waits instead
  testing::ExpectBitIdenticalTrajectories(a.system->FrameTrajectory(),
                                          b.system->FrameTrajectory(), 80);
  EXPECT_EQ(a.system->Stats().points, b.system->Stats().points);
  // The semantic threads read the poses mapping settled: the same batches.
  const SemanticSnapshot sa = a.system->Semantic(), sb = b.system->Semantic();
  ASSERT_FALSE(sa.batches.empty());
  ASSERT_EQ(sa.batches.size(), sb.batches.size());
  for (size_t i = 0; i < sa.batches.size(); ++i) {
    const BatchRecord &ba = sa.batches[i], &bb = sb.batches[i];
    EXPECT_EQ(ba.reference, bb.reference) << i;
    EXPECT_EQ(ba.depth_stats.kept, bb.depth_stats.kept) << i;
    ASSERT_EQ(ba.objects.size(), bb.objects.size()) << i;
    for (size_t j = 0; j < ba.objects.size(); ++j) {
      EXPECT_EQ(ba.objects[j].weight, bb.objects[j].weight) << i;
      EXPECT_EQ(ba.objects[j].centroid_ref, bb.objects[j].centroid_ref) << i;
    }
  }
  ASSERT_EQ(sa.objects.size(), sb.objects.size());
  for (size_t i = 0; i < sa.objects.size(); ++i)
    EXPECT_EQ(sa.objects[i].object.centroid_world, sb.objects[i].object.centroid_world);
  std::printf("lockstep: %zu poses, %d keyframes created, %zu batches, %zu objects\n",
              a.system->FrameTrajectory().size(), a.keyframes_created, sa.batches.size(),
              sa.objects.size());
}

// Lost while the map is young, the system starts over (Tracker::Options::
// reset_below_keyframes): 80 frames of the flight, 20 black ones, then the
// flight from frame 100 on. With the rule the second half is tracked in a new
// map; without it the old map stays and nothing resets.
TEST(SystemThreads, LostWithAYoungMapStartsOver) {
  const Flight& flight = TheFlight();
  const auto fly = [&](int reset_below_keyframes) {
    SystemOptions options;
    options.mode = PipelineMode::kLockstep;
    options.semantic.enabled = false;
    options.tracker.reset_below_keyframes = reset_below_keyframes;
    auto system = std::make_unique<System>(flight.camera, options, TheVocabulary(),
                                           nullptr, std::nullopt);
    const cv::Mat black = cv::Mat::zeros(flight.gray[0].size(), CV_8UC1);
    for (size_t k = 0; k < flight.gray.size(); ++k) {
      const bool blind = k >= 80 && k < 100;
      system->Track(blind ? black : flight.gray[k], flight.truth[k].t_ns);
    }
    system->Finish();
    return system;
  };
  const auto started_over = fly(1000);
  EXPECT_EQ(started_over->Stats().resets, 1);
  const std::vector<StampedPose> second = started_over->FrameTrajectory();
  ASSERT_GT(second.size(), 40u);
  EXPECT_GE(second.front().t_ns, flight.truth[100].t_ns);  // the first map is gone
  EXPECT_EQ(started_over->frames().back().state, TrackingState::kOk);
  const AteResult ate = ComputeAte(second, flight.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  EXPECT_LT(ate.resultant.rmse, 0.05) << "ATE RMSE " << ate.resultant.rmse << " m";

  const auto kept = fly(0);
  EXPECT_EQ(kept->Stats().resets, 0);
  const std::vector<StampedPose> first = kept->FrameTrajectory();
  ASSERT_FALSE(first.empty());
  EXPECT_LT(first.front().t_ns, flight.truth[80].t_ns);  // the first map stays
  std::printf("reset: %zu poses from %.2f s in the new map; kept: %zu poses\n",
              second.size(), NsToSeconds(second.front().t_ns), first.size());
}

}  // namespace
}  // namespace ptisim::slam
