#include "slam/map/map.h"

#include <gtest/gtest.h>

namespace ptisim::slam {
namespace {

// A keyframe with `n` keypoints at level 0 and descriptors all different.
Keyframe MakeKeyframe(int n, const Eigen::Vector3d& center) {
  Keyframe kf;
  std::vector<cv::KeyPoint> keypoints(static_cast<size_t>(n),
                                      cv::KeyPoint(10.0f, 10.0f, 31.0f));
  cv::Mat descriptors(n, 32, CV_8U);
  for (int i = 0; i < n; ++i) descriptors.row(i).setTo(i % 256);
  kf.features =
      Features::From(keypoints, descriptors, Camera{}, ImageBounds::Of(Camera{}));
  kf.cam_from_world = Rigid3d(Eigen::Quaterniond::Identity(), -center);
  return kf;
}

// Keyframes 1..4 on a line; every point seen by the keyframes listed.
struct Fixture {
  Map map{ScalePyramid::Make(8, 1.2)};
  std::vector<KeyframeId> ids;
  Fixture() {
    for (int k = 0; k < 4; ++k)
      ids.push_back(map.AddKeyframe(MakeKeyframe(60, Eigen::Vector3d(k, 0, 0))).id);
    map.keyframe(ids[0])->fixed = true;
  }
  void AddPoint(const std::vector<int>& keyframes, int index) {
    MapPoint& p = map.AddPoint(Eigen::Vector3d(0.1 * index, 0, 5), ids[keyframes[0]]);
    for (int k : keyframes) map.AddObservation(p.id, ids[k], index);
    map.UpdatePointStatistics(p.id);
  }
};

TEST(Map, CovisibilityCountsSharedPointsAndBuildsTheTree) {
  Fixture f;
  for (int i = 0; i < 20; ++i) f.AddPoint({0, 1, 2}, i);  // 20 shared by 0, 1, 2
  for (int i = 20; i < 40; ++i) f.AddPoint({2, 3}, i);    // 20 shared by 2, 3
  for (KeyframeId id : f.ids) f.map.UpdateConnections(id);
  const Keyframe* k2 = f.map.keyframe(f.ids[2]);
  EXPECT_EQ(k2->covisibility.at(f.ids[0]), 20);
  EXPECT_EQ(k2->covisibility.at(f.ids[3]), 20);
  EXPECT_EQ(f.map.keyframe(f.ids[3])->covisibility.count(f.ids[0]), 0u);
  EXPECT_EQ(f.map.keyframe(f.ids[1])->parent, f.ids[0]);
  EXPECT_EQ(f.map.keyframe(f.ids[3])->parent, f.ids[2]);
  EXPECT_EQ(k2->BestCovisible(1).size(), 1u);
}

TEST(Map, ErasedKeyframeReparentsChildrenAndKeepsItsPose) {
  Fixture f;
  for (int i = 0; i < 20; ++i) f.AddPoint({0, 1, 2, 3}, i);
  for (KeyframeId id : f.ids) f.map.UpdateConnections(id);
  ASSERT_EQ(f.map.keyframe(f.ids[2])->parent, f.ids[0]);
  // Make keyframe 1 the parent of 2 and 3, then remove it.
  for (int k : {2, 3}) {
    Keyframe* kf = f.map.keyframe(f.ids[k]);
    f.map.keyframe(kf->parent)->children.erase(kf->id);
    kf->parent = f.ids[1];
    f.map.keyframe(f.ids[1])->children.insert(kf->id);
  }
  const Rigid3d pose1 = f.map.keyframe(f.ids[1])->cam_from_world;
  f.map.EraseKeyframe(f.ids[1]);
  EXPECT_EQ(f.map.keyframe(f.ids[1]), nullptr);
  for (int k : {2, 3}) {
    const KeyframeId parent = f.map.keyframe(f.ids[k])->parent;
    EXPECT_NE(parent, f.ids[1]);
    EXPECT_NE(f.map.keyframe(parent), nullptr);
  }
  // Its pose follows its parent (keyframe 0) after removal.
  const std::optional<Rigid3d> pose = f.map.KeyframePose(f.ids[1]);
  ASSERT_TRUE(pose);
  EXPECT_LT((pose->translation - pose1.translation).norm(), 1e-12);
  f.map.keyframe(f.ids[0])->cam_from_world.translation += Eigen::Vector3d(0, 1, 0);
  EXPECT_LT((f.map.KeyframePose(f.ids[1])->translation - pose1.translation -
             Eigen::Vector3d(0, 1, 0))
                .norm(),
            1e-12);
  // Observations of the removed keyframe are gone.
  for (const auto& [id, p] : f.map.points())
    EXPECT_EQ(p.observations.count(f.ids[1]), 0u);
}

TEST(Map, PointsWithOneViewLeftAreRemovedAndReplaceMerges) {
  Fixture f;
  f.AddPoint({0, 1}, 0);
  f.AddPoint({2, 3}, 1);
  const PointId a = f.map.points().begin()->first;
  const PointId b = std::next(f.map.points().begin())->first;
  f.map.ReplacePoint(b, a);
  EXPECT_EQ(f.map.point(b), nullptr);
  EXPECT_EQ(f.map.point(a)->observations.size(), 4u);
  EXPECT_EQ(f.map.keyframe(f.ids[3])->points[1], a);
  f.map.EraseObservation(a, f.ids[0]);
  f.map.EraseObservation(a, f.ids[1]);
  f.map.EraseObservation(a, f.ids[2]);
  EXPECT_EQ(f.map.point(a), nullptr);  // one view cannot hold a point
  EXPECT_EQ(f.map.keyframe(f.ids[3])->points[1], kNoId);
}

}  // namespace
}  // namespace ptisim::slam
