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

// The atlas: a detached map keeps everything and this one counts ids on; a
// map absorbed through a similarity sees every point where it saw it (the
// points in each camera frame scale with the map), keeps the relative pose
// of an erased keyframe, and loses its gauge flag.
TEST(Map, DetachedMapsAbsorbThroughASimilarity) {
  Fixture f;
  for (int i = 0; i < 20; ++i) f.AddPoint({0, 1, 2, 3}, i);
  for (KeyframeId id : f.ids) f.map.UpdateConnections(id);
  std::map<std::pair<KeyframeId, PointId>, Eigen::Vector3d> seen;  // in each camera
  for (const auto& [pid, p] : f.map.points())
    for (const auto& [kid, index] : p.observations)
      seen[{kid, pid}] = f.map.keyframe(kid)->cam_from_world * p.position;
  f.map.EraseKeyframe(f.ids[2]);
  const Rigid3d erased_before = *f.map.KeyframePose(f.ids[2]);
  const size_t points = f.map.PointCount();

  std::unique_ptr<Map> detached = f.map.Detach();
  EXPECT_EQ(f.map.KeyframeCount(), 0u);
  EXPECT_EQ(detached->KeyframeCount(), 3u);
  EXPECT_EQ(detached->PointCount(), points);
  const KeyframeId next = f.map.AddKeyframe(MakeKeyframe(10, Eigen::Vector3d::Zero())).id;
  EXPECT_GT(next, f.ids.back());  // ids of one atlas never collide

  const Sim3d moved(
      2.5,
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(4, -1, 2));
  f.map.Absorb(std::move(*detached), moved);
  EXPECT_EQ(detached->KeyframeCount(), 0u);
  EXPECT_EQ(f.map.KeyframeCount(), 4u);
  EXPECT_FALSE(f.map.keyframe(f.ids[0])->fixed);
  for (const auto& [key, in_camera] : seen) {
    const Keyframe* kf = f.map.keyframe(key.first);
    if (kf == nullptr) continue;  // the erased one
    const Eigen::Vector3d now = kf->cam_from_world * f.map.point(key.second)->position;
    EXPECT_LT((now - 2.5 * in_camera).norm(), 1e-9);
  }
  // The erased keyframe's centre moved with the map.
  const Eigen::Vector3d erased_centre =
      f.map.KeyframePose(f.ids[2])->Inverse().translation;
  EXPECT_LT((erased_centre - moved * erased_before.Inverse().translation).norm(), 1e-9);
}

}  // namespace
}  // namespace ptisim::slam
