// slam::System's five threads on a synthetic flight rendered without sim/
// (tests/slam/testing): in realtime mode tracking, local mapping, loop
// closing, segmentation and semantic positioning run free - what the
// ThreadSanitizer pass of tools/test watches - and every keyframe must still
// come through each stage once; lockstep runs must be bit-identical.

#include <algorithm>
#include <cmath>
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
    f.camera = synthetic::SmallCamera();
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

// The atlas on the synthetic flight: frames given by index into it (-1: a
// black frame), timestamps going on at the camera rate.
struct AtlasRun {
  std::unique_ptr<System> system;
  std::vector<StampedPose> truth;  // of the frames given
};

AtlasRun FlyFrames(const std::vector<int>& frames, int reset_below_keyframes, bool atlas,
                   bool relocalise_in_other_maps = true, int atlas_min_keyframes = 10) {
  const Flight& flight = TheFlight();
  SystemOptions options;
  options.mode = PipelineMode::kLockstep;
  options.semantic.enabled = false;
  options.atlas = atlas;
  options.tracker.reset_below_keyframes = reset_below_keyframes;
  options.tracker.new_map_after_lost_s = 0.0;
  options.tracker.relocalise_in_other_maps = relocalise_in_other_maps;
  options.atlas_min_keyframes = atlas_min_keyframes;
  AtlasRun run;
  run.system = std::make_unique<System>(flight.camera, options, TheVocabulary(), nullptr,
                                        std::nullopt);
  const cv::Mat black = cv::Mat::zeros(flight.gray[0].size(), CV_8UC1);
  const TimestampNs step = flight.truth[1].t_ns - flight.truth[0].t_ns;
  for (size_t k = 0; k < frames.size(); ++k) {
    const TimestampNs t_ns = flight.truth[0].t_ns + static_cast<TimestampNs>(k) * step;
    if (frames[k] < 0) {
      run.system->Track(black, t_ns);
      continue;
    }
    const size_t frame = static_cast<size_t>(frames[k]);
    run.system->Track(flight.gray[frame], t_ns);
    run.truth.push_back({t_ns, flight.truth[frame].world_from_cam});
  }
  run.system->Finish();
  return run;
}

// Frames a..b of the flight, either way.
std::vector<int> Stretch(int a, int b) {
  std::vector<int> frames;
  for (int f = a; f != b; f += a < b ? 1 : -1) frames.push_back(f);
  frames.push_back(b);
  return frames;
}

std::vector<int> Concat(std::initializer_list<std::vector<int>> parts) {
  std::vector<int> all;
  for (const std::vector<int>& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

// 80 frames of the flight, 20 black ones, then the flight from frame 100 on:
// lost while the map is young (Tracker::Options::reset_below_keyframes).
std::vector<int> BlindInTheMiddle() {
  return Concat({Stretch(0, 79), std::vector<int>(20, -1), Stretch(100, 179)});
}

// The poses of the frames tracked in map `serial`, as tracked.
std::vector<StampedPose> OnlinePosesOfMap(const System& system, int serial) {
  std::vector<StampedPose> poses;
  for (const FrameRecord& f : system.frames()) {
    if (f.state == TrackingState::kOk && f.map == serial)
      poses.push_back({f.t_ns, f.cam_from_world_online.Inverse()});
  }
  return poses;
}

// truth_from_map of a map's poses over a short stretch: the rotation from
// the last camera's orientation (positions along a short arc leave it
// loose), scale and translation fitted to the positions with it.
Sim3d LocalTruthFrom(const std::vector<StampedPose>& poses,
                     const std::vector<StampedPose>& truth) {
  std::map<TimestampNs, Rigid3d> truth_at;
  for (const StampedPose& p : truth) truth_at[p.t_ns] = p.world_from_cam;
  const Eigen::Quaterniond rotation = truth_at.at(poses.back().t_ns).rotation *
                                      poses.back().world_from_cam.rotation.conjugate();
  Eigen::Vector3d mean_estimate = Eigen::Vector3d::Zero(), mean_truth = mean_estimate;
  for (const StampedPose& p : poses) {
    mean_estimate += rotation * p.world_from_cam.translation / poses.size();
    mean_truth += truth_at.at(p.t_ns).translation / poses.size();
  }
  double num = 0.0, den = 0.0;
  for (const StampedPose& p : poses) {
    const Eigen::Vector3d e = rotation * p.world_from_cam.translation - mean_estimate;
    num += e.dot(truth_at.at(p.t_ns).translation - mean_truth);
    den += e.squaredNorm();
  }
  const double scale = num / den;
  return Sim3d(scale, rotation, mean_truth - scale * mean_estimate);
}

// Lost while young (20 black frames after frame 79), tracking starts a new
// map at the far end of the arc (frame 179), where the first map never was;
// flying back along the arc to its start, the loop closer recognises the
// first map's places and merges it in. Relocalisation in the first map is
// off, so that the new map grows (this small world is recognised from
// anywhere on the arc: see the next test).
TEST(SystemAtlas, AMapLostWhileYoungIsMergedBackThroughTheRightSimilarity) {
  const AtlasRun run = FlyFrames(
      Concat({Stretch(0, 79), std::vector<int>(20, -1), Stretch(179, 0)}), 1000, true,
      /*relocalise_in_other_maps=*/false);
  const SystemStats stats = run.system->Stats();
  EXPECT_EQ(stats.resets, 1);
  ASSERT_EQ(stats.maps.size(), 2u);
  ASSERT_EQ(stats.merges, 1);
  ASSERT_EQ(stats.map_merges.size(), 1u);
  EXPECT_EQ(stats.map_merges[0].merged_map, 1);
  EXPECT_EQ(stats.maps[0].merged_into, 2);
  EXPECT_TRUE(stats.maps[0].final && stats.maps[1].final);

  // Both halves are in the final trajectory, under one similarity to the truth.
  const std::vector<StampedPose> merged = run.system->FrameTrajectory();
  ASSERT_LT(merged.front().t_ns, run.truth[80].t_ns);
  ASSERT_GT(merged.back().t_ns, run.truth[100].t_ns);
  EXPECT_EQ(run.system->frames().back().state, TrackingState::kOk);
  const AteResult ate = ComputeAte(merged, run.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;

  // The merge's similarity against the one the truth gives at the seam: map
  // 1's last 2 s before it was lost and map 2's last 2 s before the merge
  // see the same place; each is related to the truth there (LocalTruthFrom).
  const TimestampNs merged_at = stats.map_merges[0].t_ns;
  const auto last_two_seconds = [&](int serial, TimestampNs until) {
    std::vector<StampedPose> poses;
    for (const StampedPose& p : OnlinePosesOfMap(*run.system, serial))
      if (p.t_ns <= until && p.t_ns + 2 * kNsPerSecond >= until) poses.push_back(p);
    return poses;
  };
  const std::vector<StampedPose> map1 = OnlinePosesOfMap(*run.system, 1);
  const Sim3d truth_from_map1 =
      LocalTruthFrom(last_two_seconds(1, map1.back().t_ns), run.truth);
  const Sim3d truth_from_map2 = LocalTruthFrom(last_two_seconds(2, merged_at), run.truth);
  const Sim3d expected = truth_from_map2.Inverse() * truth_from_map1;
  const Sim3d& found = stats.map_merges[0].active_from_merged;
  const double scale_error = found.scale / expected.scale - 1.0;
  const double angle_error_deg =
      found.rotation.angularDistance(expected.rotation) * 180.0 / M_PI;
  // Where map 1's last camera lands, in truth metres.
  const Eigen::Vector3d seam = map1.back().world_from_cam.translation;
  const double seam_error_m =
      (found * seam - expected * seam).norm() * truth_from_map2.scale;
  std::printf(
      "atlas: merged at %.2f s, %zu poses, ATE %.2f cm; the merge against the truth at "
      "the seam: scale %+.2f %%, rotation %.3f deg, map 1's last camera %.2f cm\n",
      NsToSeconds(merged_at), merged.size(), 100 * ate.resultant.rmse, 100 * scale_error,
      angle_error_deg, 100 * seam_error_m);
  // Bounds: a few times what a map's poses err by on this flight (ATE about
  // a centimetre on the 2.4 m arc, orientation a few tenths of a degree). The
  // scale is printed, not bounded: fitted over 2 s of poses as tracked it is
  // itself uncertain by several percent here (+3.5 % on this flight; +5.2 to
  // +7.4 % over windows of 1 to 4 s on a variant), while the merged
  // trajectory below holds both halves under one similarity to 0.7 cm.
  EXPECT_LT(angle_error_deg, 1.0);
  EXPECT_LT(seam_error_m, 0.03);
  EXPECT_LT(ate.resultant.rmse, 0.03) << "ATE RMSE " << ate.resultant.rmse << " m";
}

// Lost while young over 20 black frames, the flight going on where it was:
// before a new map is initialised, relocalisation finds the first map again
// (it searches the inactive maps too) and tracking goes on in it.
TEST(SystemAtlas, RelocalisationGoesBackIntoTheLostMap) {
  const AtlasRun run = FlyFrames(BlindInTheMiddle(), 1000, true);
  const SystemStats stats = run.system->Stats();
  EXPECT_EQ(stats.resets, 1);
  EXPECT_EQ(stats.merges, 0);
  EXPECT_EQ(stats.final_map, 1);
  const std::vector<StampedPose> both = run.system->FrameTrajectory();
  ASSERT_LT(both.front().t_ns, run.truth[79].t_ns);
  int after = 0;
  for (const StampedPose& p : both) after += p.t_ns > run.truth[79].t_ns;
  EXPECT_GE(after, 75);  // of the 80 frames after the black ones
  const AteResult ate = ComputeAte(both, run.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  EXPECT_LT(ate.resultant.rmse, 0.03) << "ATE RMSE " << ate.resultant.rmse << " m";
  std::printf("relocalised back: %zu poses, %d after the black frames, ATE %.2f cm\n",
              both.size(), after, 100 * ate.resultant.rmse);
}

// A lost map too small to keep (atlas_min_keyframes) is discarded, even when
// it tracked more frames than the map the flight ends in: the outputs come
// from a map that is there (a campaign run aborted on this).
TEST(SystemAtlas, ADiscardedMapIsNeverTheFinalOne) {
  const AtlasRun run =
      FlyFrames(Concat({Stretch(0, 79), std::vector<int>(20, -1), Stretch(100, 139)}),
                1000, true, true, /*atlas_min_keyframes=*/1000);
  const SystemStats stats = run.system->Stats();
  ASSERT_EQ(stats.maps.size(), 2u);
  EXPECT_GT(stats.maps[0].tracked_frames, stats.maps[1].tracked_frames);
  EXPECT_EQ(stats.final_map, 2);
  const std::vector<StampedPose> poses = run.system->FrameTrajectory();
  ASSERT_FALSE(poses.empty());
  EXPECT_GT(poses.front().t_ns, run.truth[79].t_ns);
}

// Without the atlas the lost map is discarded; without the young-map rule it
// stays and nothing resets.
TEST(SystemAtlas, WithoutTheAtlasTheLostMapIsDiscarded) {
  const AtlasRun discarded = FlyFrames(BlindInTheMiddle(), 1000, false);
  EXPECT_EQ(discarded.system->Stats().resets, 1);
  EXPECT_EQ(discarded.system->Stats().merges, 0);
  const std::vector<StampedPose> second = discarded.system->FrameTrajectory();
  ASSERT_GT(second.size(), 40u);
  EXPECT_GE(second.front().t_ns, discarded.truth[80].t_ns);  // the first map is gone
  EXPECT_EQ(discarded.system->frames().back().state, TrackingState::kOk);
  const AteResult ate = ComputeAte(second, discarded.truth, Alignment::kSim3);
  ASSERT_TRUE(ate.ok()) << ate.failure;
  EXPECT_LT(ate.resultant.rmse, 0.05) << "ATE RMSE " << ate.resultant.rmse << " m";

  const AtlasRun kept = FlyFrames(BlindInTheMiddle(), 0, true);
  EXPECT_EQ(kept.system->Stats().resets, 0);
  const std::vector<StampedPose> first = kept.system->FrameTrajectory();
  ASSERT_FALSE(first.empty());
  EXPECT_LT(first.front().t_ns, kept.truth[79].t_ns);  // the first map stays
}

}  // namespace
}  // namespace ptisim::slam
