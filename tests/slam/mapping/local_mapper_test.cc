#include "slam/mapping/local_mapper.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "tests/slam/optim/synthetic_scene.h"

namespace ptisim::slam {
namespace {

using testing::MakeSyntheticScene;
using testing::SyntheticScene;
using testing::SyntheticSceneOptions;

constexpr int kKeyframes = 6;

// A map of the synthetic scene, expressed in the first camera's frame (the
// first keyframe at the origin and fixed, as after initialisation), with
// noisy pixels and perturbed free poses and points so that BA has work.
struct Fixture {
  SyntheticScene scene;
  Map map{ScalePyramid::Make(8, 1.2)};
  std::vector<KeyframeId> ids;

  Fixture() {
    SyntheticSceneOptions o;
    o.num_cameras = kKeyframes;
    o.num_points = 200;
    o.noise_px = 0.5;
    o.max_octave = 0;
    scene = MakeSyntheticScene(o);
    const Rigid3d first_from_world = scene.cam_from_world[0];
    const Rigid3d world_from_first = first_from_world.Inverse();
    Rng rng(7);
    auto jitter = [&](double sigma) {
      return Eigen::Vector3d(rng.Normal(0, sigma), rng.Normal(0, sigma),
                             rng.Normal(0, sigma));
    };
    std::vector<std::vector<int>> keypoint_of(scene.points_world.size(),
                                              std::vector<int>(kKeyframes, -1));
    for (int c = 0; c < kKeyframes; ++c) {
      std::vector<cv::KeyPoint> keypoints;
      for (const auto& obs : scene.observations) {
        if (obs.camera != c) continue;
        keypoint_of[static_cast<size_t>(obs.point)][static_cast<size_t>(c)] =
            static_cast<int>(keypoints.size());
        keypoints.emplace_back(static_cast<float>(obs.pixel.x()),
                               static_cast<float>(obs.pixel.y()), 31.0f, -1.0f, 0.0f,
                               obs.octave);
      }
      cv::Mat descriptors(static_cast<int>(keypoints.size()), 32, CV_8U);
      for (int i = 0; i < descriptors.rows; ++i) {
        for (int b = 0; b < 32; ++b)
          descriptors.at<uint8_t>(i, b) = static_cast<uint8_t>(rng.UniformInt(0, 255));
      }
      Keyframe kf;
      kf.features = Features::From(keypoints, descriptors, scene.camera,
                                   ImageBounds::Of(scene.camera));
      kf.cam_from_world = scene.cam_from_world[static_cast<size_t>(c)] * world_from_first;
      if (c > 0) kf.cam_from_world.translation += jitter(0.02);
      ids.push_back(map.AddKeyframe(std::move(kf)).id);
    }
    map.keyframe(ids[0])->fixed = true;
    for (size_t p = 0; p < scene.points_world.size(); ++p) {
      int views = 0;
      for (int index : keypoint_of[p]) views += index >= 0;
      if (views < 2) continue;
      MapPoint& point =
          map.AddPoint(first_from_world * scene.points_world[p] + jitter(0.02), ids[0]);
      for (int c = 0; c < kKeyframes; ++c) {
        const int index = keypoint_of[p][static_cast<size_t>(c)];
        if (index >= 0) map.AddObservation(point.id, ids[static_cast<size_t>(c)], index);
      }
      map.UpdatePointStatistics(point.id);
    }
    for (KeyframeId id : ids) map.UpdateConnections(id);
  }

  double DistanceToOrigin(int keyframe) const {
    return map.keyframe(ids[static_cast<size_t>(keyframe)])->Center().norm();
  }

  LocalMapper::Result ProcessLast(int scale_anchor_min_keyframes) {
    LocalMapper::Options options;
    options.scale_anchor_min_keyframes = scale_anchor_min_keyframes;
    LocalMapper mapper(scene.camera, options, &map, nullptr);
    return mapper.Process(ids.back(), false);
  }
};

TEST(LocalMapper, WholeMapWindowOfEnoughKeyframesHoldsTheScale) {
  Fixture f;
  const double before = f.DistanceToOrigin(1);
  const LocalMapper::Result r = f.ProcessLast(kKeyframes);
  ASSERT_TRUE(r.ran_ba);
  EXPECT_TRUE(r.scale_anchored);
  // Keyframe 1, the oldest free one, keeps its distance to the first.
  EXPECT_NEAR(f.DistanceToOrigin(1), before, 1e-9);
}

TEST(LocalMapper, SmallerWindowOrZeroLeavesTheScaleFree) {
  for (int min_keyframes : {kKeyframes + 1, 0}) {
    Fixture f;
    const double before = f.DistanceToOrigin(1);
    const LocalMapper::Result r = f.ProcessLast(min_keyframes);
    ASSERT_TRUE(r.ran_ba) << min_keyframes;
    EXPECT_FALSE(r.scale_anchored) << min_keyframes;
    // The free gauge lets the whole map shrink or grow: the distance moves.
    EXPECT_GT(std::abs(f.DistanceToOrigin(1) - before), 1e-6) << min_keyframes;
  }
}

}  // namespace
}  // namespace ptisim::slam
