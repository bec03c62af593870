#include "slam/semantic/object_map.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace ptisim::slam {
namespace {

// 640 x 480, fx = fy = 500, principal point at the centre, no distortion.
const Camera kCamera;

// The single RoI of a segmentation that is `rect` (pixels) filled.
GridRoi RoiFromRect(const cv::Rect& rect) {
  cv::Mat mask = cv::Mat::zeros(kCamera.height, kCamera.width, CV_8UC1);
  mask(rect & cv::Rect(0, 0, kCamera.width, kCamera.height)).setTo(255);
  std::vector<GridRoi> rois = ExtractGridRois(mask, GridRoiOptions());
  EXPECT_EQ(rois.size(), 1u);
  return rois.empty() ? GridRoi() : rois[0];
}

// A batch object for an object centred at `centroid_world` seen from a
// reference camera `world_from_ref`: a fronto-parallel grid of 11 x 11 points
// of half size `half_size_m` in the reference frame around its centroid, its
// RoI the projected bounding box, and weight `weight` (point count if 0).
BatchObject MakeObject(const Rigid3d& world_from_ref,
                       const Eigen::Vector3d& centroid_world, int weight = 0,
                       double half_size_m = 0.3) {
  BatchObject object;
  object.centroid_ref = world_from_ref.Inverse() * centroid_world;
  double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
  for (int i = -5; i <= 5; ++i) {
    for (int j = -5; j <= 5; ++j) {
      const Eigen::Vector3d p =
          object.centroid_ref + Eigen::Vector3d(i, j, 0) * (half_size_m / 5.0);
      object.points_ref.push_back(p);
      const Eigen::Vector2d pixel = *kCamera.ImgFromCam(p);
      u_min = std::min(u_min, pixel.x());
      u_max = std::max(u_max, pixel.x());
      v_min = std::min(v_min, pixel.y());
      v_max = std::max(v_max, pixel.y());
    }
  }
  object.roi = RoiFromRect(cv::Rect(
      cv::Point(static_cast<int>(std::floor(u_min)), static_cast<int>(std::floor(v_min))),
      cv::Point(static_cast<int>(std::ceil(u_max)) + 1,
                static_cast<int>(std::ceil(v_max)) + 1)));
  object.weight = weight > 0 ? weight : static_cast<int>(object.points_ref.size());
  return object;
}

// world_from_cam of a camera at `x_m` on the x axis looking along +z (the
// OpenCV camera frame equals the SLAM world frame up to the shift), turned by
// `yaw_rad` about the camera's y axis.
Rigid3d CameraAt(double x_m, double yaw_rad = 0.0) {
  return Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY())),
                 Eigen::Vector3d(x_m, 0, 0));
}

// Default options but eq. 3's scalar point-count weights (depth_sigma_ratio
// 1), whose closed forms most tests below check; the shaped weights have a
// test of their own.
ObjectMap::Options Eq3Options() {
  ObjectMap::Options options;
  options.depth_sigma_ratio = 1.0;
  return options;
}

ObjectMap::Options ConfirmAfter(
    int batches, double merge_radius_ratio = ObjectMap::Options{}.merge_radius_ratio) {
  ObjectMap::Options options = Eq3Options();
  options.confirm_batches = batches;
  options.merge_radius_ratio = merge_radius_ratio;
  return options;
}

ObjectMap::Options CullAfter(int batches) {
  ObjectMap::Options options = Eq3Options();
  options.cull_unfound_batches = batches;
  return options;
}

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                double tolerance = 1e-12) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, tolerance)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

TEST(ObjectMapOptions, Check) {
  EXPECT_TRUE(ObjectMap::Options().Check());
  ObjectMap::Options bad;
  bad.confirm_batches = 0;
  EXPECT_FALSE(bad.Check());
  bad = ObjectMap::Options();
  bad.distance_ratio = 0.0;
  EXPECT_FALSE(bad.Check());
  bad = ObjectMap::Options();
  bad.keep_apart_batches = -1;
  EXPECT_FALSE(bad.Check());
  bad = ObjectMap::Options();
  bad.depth_sigma_ratio = 0.5;
  EXPECT_FALSE(bad.Check());
}

TEST(ObjectMap, ReobservedObjectFusesWithWeightedMean) {
  ObjectMap map(ConfirmAfter(1));
  const Rigid3d kf1 = CameraAt(0.0);
  ObjectMap::BatchResult r0 =
      map.AddBatch(0, 1, kf1, kCamera, {MakeObject(kf1, {0, 0, 5}, 100)});
  EXPECT_EQ(r0.created, 1);
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(r0.object_ids, std::vector<int>{1});

  // Second batch from another keyframe, shifted and turned: the object is
  // measured at (0.1, -0.05, 5.2) with three times the points.
  const Rigid3d kf2 = CameraAt(0.5, 0.08);
  const Eigen::Vector3d seen(0.1, -0.05, 5.2);
  ObjectMap::BatchResult r1 =
      map.AddBatch(1, 2, kf2, kCamera, {MakeObject(kf2, seen, 300)});
  EXPECT_EQ(r1.fused, 1);
  EXPECT_EQ(r1.created, 0);
  EXPECT_EQ(r1.object_ids, std::vector<int>{1});
  ASSERT_EQ(map.objects().size(), 1u);
  const MappedObject& object = map.objects()[0];
  EXPECT_EQ(object.id, 1);
  EXPECT_DOUBLE_EQ(object.weight, 400.0);
  // Eq. 3: (100 * (0, 0, 5) + 300 * (0.1, -0.05, 5.2)) / 400.
  ExpectNear(object.centroid_world, Eigen::Vector3d(0.075, -0.0375, 5.15));
  ASSERT_EQ(object.observations.size(), 2u);
  EXPECT_EQ(object.observations[1].batch, 1u);
  EXPECT_EQ(object.observations[1].reference_keyframe, 2u);
  EXPECT_EQ(object.observations[1].weight, 300);
  ExpectNear(object.observations[1].centroid_ref, kf2.Inverse() * seen);
}

TEST(ObjectMap, DepthSigmaRatioLetsCrossingViewsFixEachOthersDepth) {
  // The object at (0, 0, 5), seen along +z from the origin with a depth 0.1
  // too long, then along -x from (5, 0, 5) with a depth 0.15 too short, with
  // equal weights. Information w (I + (1/k^2 - 1) u u^T) per view gives
  // (0.15, 0, 5 + 0.1) / (k^2 + 1) off the truth: the weighted mean (eq. 3)
  // at k = 1, a third of that at k = sqrt(2), and 1/10 at k = 3.
  const Eigen::Vector3d truth(0, 0, 5);
  const Rigid3d front = CameraAt(0.0);
  const Rigid3d side(
      Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d(5, 0, 5));
  for (const double k : {1.0, std::sqrt(2.0), 3.0}) {
    ObjectMap::Options options = ConfirmAfter(1);
    options.depth_sigma_ratio = k;
    ObjectMap map(options);
    map.AddBatch(0, 1, front, kCamera, {MakeObject(front, {0, 0, 5.1}, 100)});
    const ObjectMap::BatchResult fused =
        map.AddBatch(1, 2, side, kCamera, {MakeObject(side, {0.15, 0, 5}, 100)});
    EXPECT_EQ(fused.fused, 1) << "k " << k;
    ASSERT_EQ(map.objects().size(), 1u) << "k " << k;
    ExpectNear(map.objects()[0].centroid_world,
               truth + Eigen::Vector3d(0.15, 0, 0.1) / (k * k + 1), 1e-12);
    EXPECT_DOUBLE_EQ(map.objects()[0].weight, 200.0);
  }
}

TEST(ObjectMap, ThreeBatchRuleRejectsGhostAndConfirmsObject) {
  ObjectMap map{Eq3Options()};
  const Eigen::Vector3d real(0, 0, 5), ghost(1.2, 0, 5);
  const auto pose = [](int batch) { return CameraAt(0.1 * batch); };

  ObjectMap::BatchResult r0 = map.AddBatch(
      0, 1, pose(0), kCamera, {MakeObject(pose(0), real), MakeObject(pose(0), ghost)});
  EXPECT_EQ(r0.object_ids, (std::vector<int>{0, 0}));
  EXPECT_EQ(r0.candidates, 2);
  EXPECT_EQ(map.pending_candidates(), 2);

  ObjectMap::BatchResult r1 =
      map.AddBatch(1, 2, pose(1), kCamera, {MakeObject(pose(1), real)});
  EXPECT_EQ(r1.object_ids, std::vector<int>{0});
  EXPECT_EQ(r1.candidates, 1);
  EXPECT_EQ(map.pending_candidates(), 1);  // the ghost missed a batch
  EXPECT_TRUE(map.objects().empty());

  ObjectMap::BatchResult r2 =
      map.AddBatch(2, 3, pose(2), kCamera, {MakeObject(pose(2), real)});
  EXPECT_EQ(r2.created, 1);
  EXPECT_EQ(r2.object_ids, std::vector<int>{1});
  EXPECT_EQ(map.pending_candidates(), 0);
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.objects()[0].observations.size(), 3u);
  EXPECT_DOUBLE_EQ(map.objects()[0].weight, 3 * 121.0);
  ExpectNear(map.objects()[0].centroid_world, real, 1e-12);

  // The ghost seen once more later is a new candidate, not an object.
  ObjectMap::BatchResult r3 = map.AddBatch(
      3, 4, pose(3), kCamera, {MakeObject(pose(3), real), MakeObject(pose(3), ghost)});
  EXPECT_EQ(r3.object_ids, (std::vector<int>{1, 0}));
  EXPECT_EQ(r3.fused, 1);
  map.AddBatch(4, 5, pose(4), kCamera, {});
  EXPECT_EQ(map.pending_candidates(), 0);
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.objects()[0].observations.size(), 4u);
}

// An object confirmed by three batches and then never observed again while
// in view is a ghost (three consistent wrong depths) and goes; one observed
// once more stays however long it is missed afterwards (a string behind the
// tower). Objects out of view are not counted as missed.
TEST(ObjectMap, AnObjectNeverObservedAgainInViewIsCulled) {
  ObjectMap map(CullAfter(5));
  const Eigen::Vector3d ghost(0, 0, 5), real(1.5, 0, 5), away(30, 0, 5);
  const Rigid3d pose = CameraAt(0.0);
  uint64_t batch = 0;
  for (; batch < 3; ++batch) {
    map.AddBatch(batch, batch + 1, pose, kCamera,
                 {MakeObject(pose, ghost), MakeObject(pose, real)});
  }
  ASSERT_EQ(map.objects().size(), 2u);
  const int ghost_id = map.objects()[0].id;
  map.AddBatch(batch, batch + 1, pose, kCamera, {MakeObject(pose, real)});
  ++batch;
  // Out of view for longer than the bar: nothing changes.
  const Rigid3d turned = CameraAt(0.0, M_PI);
  for (int k = 0; k < 10; ++k, ++batch)
    map.AddBatch(batch, batch + 1, turned, kCamera, {});
  ASSERT_EQ(map.objects().size(), 2u);
  EXPECT_EQ(map.objects()[0].visible, 1);
  // In view and unobserved: the ghost goes on its fifth batch in view.
  for (int k = 0; k < 3; ++k, ++batch) map.AddBatch(batch, batch + 1, pose, kCamera, {});
  EXPECT_EQ(map.objects().size(), 2u);
  map.AddBatch(batch, batch + 1, pose, kCamera, {});
  ++batch;
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.culled_ids(), std::vector<int>{ghost_id});
  for (int k = 0; k < 20; ++k, ++batch) map.AddBatch(batch, batch + 1, pose, kCamera, {});
  ASSERT_EQ(map.objects().size(), 1u);
  ExpectNear(map.objects()[0].centroid_world, real);
  EXPECT_EQ(map.objects()[0].found, 1);
  EXPECT_EQ(map.objects()[0].visible, 25);
}

// Observed near the image border (outside the margin that counts an object
// as in view) is still observed: such an object is never culled.
TEST(ObjectMap, AnObjectObservedNearTheBorderIsFound) {
  ObjectMap map(CullAfter(5));
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d edge(3.0, 0, 5);  // 20 px inside the right border
  for (uint64_t b = 0; b < 30; ++b)
    map.AddBatch(b, b + 1, pose, kCamera, {MakeObject(pose, edge, 0, 0.1)});
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.objects()[0].visible, 27);
  EXPECT_EQ(map.objects()[0].found, 27);
}

TEST(ObjectMap, CullingCanBeTurnedOff) {
  ObjectMap map(CullAfter(0));
  const Rigid3d pose = CameraAt(0.0);
  for (uint64_t b = 0; b < 3; ++b)
    map.AddBatch(b, b + 1, pose, kCamera, {MakeObject(pose, Eigen::Vector3d(0, 0, 5))});
  for (uint64_t b = 3; b < 100; ++b) map.AddBatch(b, b + 1, pose, kCamera, {});
  EXPECT_EQ(map.objects().size(), 1u);
  EXPECT_TRUE(map.culled_ids().empty());
}

TEST(ObjectMap, CandidateMissingABatchStartsOver) {
  ObjectMap map{Eq3Options()};
  const Eigen::Vector3d real(0.2, -0.1, 4);
  const Rigid3d pose = CameraAt(0.0);
  const std::vector<BatchObject> seen = {MakeObject(pose, real)};
  map.AddBatch(0, 1, pose, kCamera, seen);
  map.AddBatch(1, 2, pose, kCamera, seen);
  map.AddBatch(2, 3, pose, kCamera, {});  // not seen: dropped
  EXPECT_EQ(map.pending_candidates(), 0);
  map.AddBatch(3, 4, pose, kCamera, seen);
  EXPECT_EQ(map.AddBatch(4, 5, pose, kCamera, seen).created, 0);
  EXPECT_TRUE(map.objects().empty());
  EXPECT_EQ(map.AddBatch(5, 6, pose, kCamera, seen).created, 1);
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.objects()[0].observations.front().batch, 3u);

  // A gap in the batch indices also breaks the run.
  ObjectMap gaps{ObjectMap::Options()};
  gaps.AddBatch(0, 1, pose, kCamera, seen);
  gaps.AddBatch(1, 2, pose, kCamera, seen);
  EXPECT_EQ(gaps.AddBatch(3, 3, pose, kCamera, seen).created, 0);
}

TEST(ObjectMap, ObjectsConfirmedTogetherGetIdsInInputOrder) {
  ObjectMap map{Eq3Options()};
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d left(-1, 0, 6), right(1, 0, 6);
  for (int batch = 0; batch < 3; ++batch) {
    map.AddBatch(batch, batch + 1, pose, kCamera,
                 {MakeObject(pose, right), MakeObject(pose, left)});
  }
  ASSERT_EQ(map.objects().size(), 2u);
  EXPECT_EQ(map.objects()[0].id, 1);
  ExpectNear(map.objects()[0].centroid_world, right);
  EXPECT_EQ(map.objects()[1].id, 2);
  ExpectNear(map.objects()[1].centroid_world, left);
}

TEST(ObjectMap, DistanceRuleKeepsObjectOneMetreBehindSeparate) {
  ObjectMap map(ConfirmAfter(1));
  const Rigid3d kf1 = CameraAt(0.0), kf2 = CameraAt(0.05);
  const Eigen::Vector3d a(0, 0, 5);
  map.AddBatch(0, 1, kf1, kCamera, {MakeObject(kf1, a)});

  // Cluttered view: A is re-observed and a second object B sits 1 m behind it
  // on nearly the same line of sight, so A reprojects inside B's RoI.
  const BatchObject a_again = MakeObject(kf2, Eigen::Vector3d(0.02, 0, 5));
  const BatchObject b = MakeObject(kf2, Eigen::Vector3d(0, 0, 6));
  EXPECT_EQ(CellDistance(b.roi, *kCamera.ImgFromCam(kf2.Inverse() * a)), 0.0);

  // B alone is not taken for A (3-D rule)...
  ObjectMap b_only(ConfirmAfter(1));
  b_only.AddBatch(0, 1, kf1, kCamera, {MakeObject(kf1, a)});
  EXPECT_EQ(b_only.AddBatch(1, 2, kf2, kCamera, {b}).fused, 0);
  ASSERT_EQ(b_only.objects().size(), 2u);
  EXPECT_DOUBLE_EQ(b_only.objects()[0].weight, 121.0);

  // ...and with A in view too, each goes its own way.
  ObjectMap::BatchResult r = map.AddBatch(1, 2, kf2, kCamera, {b, a_again});
  EXPECT_EQ(r.object_ids, (std::vector<int>{2, 1}));
  EXPECT_EQ(r.fused, 1);
  EXPECT_EQ(r.created, 1);
  ASSERT_EQ(map.objects().size(), 2u);
  ExpectNear(map.objects()[0].centroid_world, Eigen::Vector3d(0.01, 0, 5));
  ExpectNear(map.objects()[1].centroid_world, Eigen::Vector3d(0, 0, 6));
}

TEST(ObjectMap, DistanceRuleRejectsNeighbourInsideAMergedRoi) {
  ObjectMap map(ConfirmAfter(1));
  const Rigid3d pose = CameraAt(0.0);
  map.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, Eigen::Vector3d(0, 0, 5))});
  // B is 1 m to the side; its RoI was merged with A's region by the
  // segmentation (one blob over both), so the 2-D gate passes.
  BatchObject b = MakeObject(pose, Eigen::Vector3d(1, 0, 5));
  b.roi = RoiFromRect(cv::Rect(280, 200, 180, 80));
  EXPECT_EQ(CellDistance(b.roi, Eigen::Vector2d(319.5, 239.5)), 0.0);
  ObjectMap::BatchResult r = map.AddBatch(1, 2, pose, kCamera, {b});
  EXPECT_EQ(r.fused, 0);
  EXPECT_EQ(r.created, 1);
  ASSERT_EQ(map.objects().size(), 2u);
  EXPECT_DOUBLE_EQ(map.objects()[0].weight, 121.0);
}

TEST(ObjectMap, RoiGateUsesThreeCells) {
  // A at the image centre (pixel 319.5, 239.5: cell coordinate 32.0, 24.0).
  // The re-observation has A's exact cloud, so only the 2-D gate decides.
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d a(0, 0, 5);
  for (const int roi_left_cell : {34, 35, 36}) {
    ObjectMap map(ConfirmAfter(1));
    map.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, a)});
    BatchObject again = MakeObject(pose, a);
    again.roi = RoiFromRect(cv::Rect(roi_left_cell * 10, 200, 40, 80));
    const double cells = roi_left_cell - 32.0;
    EXPECT_NEAR(CellDistance(again.roi, Eigen::Vector2d(319.5, 239.5)), cells, 1e-12);
    const ObjectMap::BatchResult r = map.AddBatch(1, 2, pose, kCamera, {again});
    EXPECT_EQ(r.fused, cells <= 3.0 ? 1 : 0) << cells << " cells";
  }
}

TEST(ObjectMap, RefreshMovesObjectsWithTheirKeyframes) {
  ObjectMap map(ConfirmAfter(1));
  const Rigid3d kf1 = CameraAt(0.0), kf2 = CameraAt(1.0, -0.1);
  const Eigen::Vector3d x1(0, 0, 5), x2(0.1, 0, 5);
  map.AddBatch(0, 1, kf1, kCamera, {MakeObject(kf1, x1, 100)});
  map.AddBatch(1, 2, kf2, kCamera, {MakeObject(kf2, x2, 300)});
  ASSERT_EQ(map.objects().size(), 1u);
  ASSERT_EQ(map.objects()[0].observations.size(), 2u);
  const Eigen::Vector3d before = map.objects()[0].centroid_world;
  ExpectNear(before, Eigen::Vector3d(0.075, 0, 5));

  // A loop closure moves both keyframes by the same rigid correction: the
  // object moves exactly by it.
  const Rigid3d delta(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.3, -0.2, 0.1));
  map.Refresh([&](uint64_t keyframe) -> std::optional<Rigid3d> {
    return delta * (keyframe == 1 ? kf1 : kf2);
  });
  ExpectNear(map.objects()[0].centroid_world, delta * before);
  EXPECT_DOUBLE_EQ(map.objects()[0].weight, 400.0);

  // Local BA moves only keyframe 2 back by the inverse correction; the lookup
  // does not know keyframe 1, which keeps its corrected pose.
  map.Refresh([&](uint64_t keyframe) -> std::optional<Rigid3d> {
    if (keyframe == 2) return kf2;
    return std::nullopt;
  });
  ExpectNear(map.objects()[0].centroid_world,
             (100.0 * (delta * x1) + 300.0 * x2) / 400.0);
  // Observations stay in their keyframe frames.
  ExpectNear(map.objects()[0].observations[1].centroid_ref, kf2.Inverse() * x2);
}

TEST(ObjectMap, RefreshAlsoMovesCandidates) {
  ObjectMap map{Eq3Options()};
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d x(0, 0, 5);
  map.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, x)});
  // Keyframe 1 turns out to be 1 m to the right: the candidate follows, and
  // the next sighting from the true pose, whose RoI is 7 cells away from the
  // stale reprojection, still extends it.
  const Rigid3d moved = CameraAt(1.0);
  map.Refresh([&](uint64_t) -> std::optional<Rigid3d> { return moved; });
  const Eigen::Vector3d x_moved = moved * x;
  map.AddBatch(1, 2, pose, kCamera, {MakeObject(pose, x_moved)});
  EXPECT_EQ(map.pending_candidates(), 1);
  ObjectMap::BatchResult r =
      map.AddBatch(2, 3, pose, kCamera, {MakeObject(pose, x_moved)});
  ASSERT_EQ(r.created, 1);
  ExpectNear(map.objects()[0].centroid_world, x_moved);
}

TEST(ObjectMap, NearbyObjectsAreAssignedOneToOne) {
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d a(0, 0, 5), b(0.25, 0, 5);
  const BatchObject a_again = MakeObject(pose, Eigen::Vector3d(0.01, 0, 5), 50);
  const BatchObject b_again = MakeObject(pose, Eigen::Vector3d(0.26, 0, 5), 70);

  // The clouds overlap so much that B's re-observation alone would be taken
  // for A: both gates pass for the crossed pair.
  // Clouds this large overlap their neighbour's centroid: merging is off
  // here, the one-to-one rule alone is under test.
  ObjectMap only_a(ConfirmAfter(1, 0.0));
  only_a.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, a)});
  EXPECT_EQ(only_a.AddBatch(1, 2, pose, kCamera, {b_again}).object_ids,
            std::vector<int>{1});

  // With both mapped, each re-observation goes to its own object.
  ObjectMap map(ConfirmAfter(1, 0.0));
  map.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, a, 100), MakeObject(pose, b, 100)});
  ASSERT_EQ(map.objects().size(), 2u);
  ObjectMap::BatchResult r = map.AddBatch(1, 2, pose, kCamera, {b_again, a_again});
  EXPECT_EQ(r.object_ids, (std::vector<int>{2, 1}));
  EXPECT_EQ(r.fused, 2);
  EXPECT_DOUBLE_EQ(map.objects()[0].weight, 150.0);
  EXPECT_DOUBLE_EQ(map.objects()[1].weight, 170.0);
  ExpectNear(map.objects()[0].centroid_world, Eigen::Vector3d(0.5 / 150.0, 0, 5));
  ExpectNear(map.objects()[1].centroid_world,
             Eigen::Vector3d((100 * 0.25 + 70 * 0.26) / 170.0, 0, 5));

  // Two batch objects competing for one mapped object: the closer one wins,
  // the other becomes a new object.
  ObjectMap single(ConfirmAfter(1, 0.0));
  single.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, a)});
  const BatchObject near = MakeObject(pose, Eigen::Vector3d(0.02, 0, 5));
  const BatchObject far = MakeObject(pose, Eigen::Vector3d(-0.12, 0, 5));
  EXPECT_EQ(single.AddBatch(1, 2, pose, kCamera, {far, near}).object_ids,
            (std::vector<int>{2, 1}));
}

// Two mapped copies of one string (the containment merge off): a batch object
// that passes both gates goes to the closer copy, and the other copy, which
// took nothing in that batch, merges into the earlier one.
TEST(ObjectMap, ACopyThatPassesTheGatesForAnotherObjectsObservationMerges) {
  const Rigid3d pose = CameraAt(0.0);
  ObjectMap map(ConfirmAfter(1, 0.0));
  map.AddBatch(0, 1, pose, kCamera,
               {MakeObject(pose, Eigen::Vector3d(0, 0, 5), 100),
                MakeObject(pose, Eigen::Vector3d(0.12, 0, 5), 50)});
  ASSERT_EQ(map.objects().size(), 2u);
  const ObjectMap::BatchResult r = map.AddBatch(
      1, 2, pose, kCamera, {MakeObject(pose, Eigen::Vector3d(0.1, 0, 5), 60)});
  EXPECT_EQ(r.object_ids, std::vector<int>{1});
  ASSERT_EQ(map.objects().size(), 1u);
  EXPECT_EQ(map.objects()[0].id, 1);
  EXPECT_EQ(map.merged_ids().at(2), 1);
  EXPECT_DOUBLE_EQ(map.objects()[0].weight, 210.0);
  ExpectNear(map.objects()[0].centroid_world,
             Eigen::Vector3d((50 * 0.12 + 60 * 0.1) / 210.0, 0, 5));
  ASSERT_EQ(map.objects()[0].observations.size(), 3u);
  EXPECT_EQ(map.objects()[0].observations[2].batch, 1u);
}

TEST(ObjectMap, ASecondCopyInsideTheFirstOnesCloudMerges) {
  const Rigid3d pose = CameraAt(0.0);
  // Radius (mean distance of the 11 x 11 grid to its centre) of a 0.1 m
  // half-size object: 0.084 m.
  const Eigen::Vector3d a(0, 0, 5), copy(0.04, 0, 5), other(0.5, 0, 5);
  ObjectMap map(ConfirmAfter(1));
  map.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, a, 100, 0.1)});
  // Two batch objects near A: one fuses, the other would start a copy.
  const ObjectMap::BatchResult r =
      map.AddBatch(1, 2, pose, kCamera,
                   {MakeObject(pose, a, 100, 0.1), MakeObject(pose, copy, 50, 0.1),
                    MakeObject(pose, other, 80, 0.1)});
  ASSERT_EQ(map.objects().size(), 2u);  // A (with its copy merged) and the other
  EXPECT_EQ(r.object_ids[0], 1);
  EXPECT_EQ(r.object_ids[1], 1);  // redirected to the object it merged into
  EXPECT_EQ(map.merged_ids().at(2), 1);
  EXPECT_DOUBLE_EQ(map.objects()[0].weight, 250.0);
  ExpectNear(map.objects()[0].centroid_world, Eigen::Vector3d(0.04 * 50 / 250.0, 0, 5));
  ExpectNear(map.objects()[1].centroid_world, other);

  ObjectMap apart(ConfirmAfter(1, 0.0));
  apart.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, a, 100, 0.1)});
  apart.AddBatch(1, 2, pose, kCamera,
                 {MakeObject(pose, a, 100, 0.1), MakeObject(pose, copy, 50, 0.1)});
  EXPECT_EQ(apart.objects().size(), 2u);  // merging off: the copy stays
}

TEST(ObjectMap, ObjectsSeenApartInThreeBatchesNeverMerge) {
  // Two strings 4 cm apart, each with a radius of 0.084 m: the merge rule
  // alone takes them for copies. Three batches that see them side by side
  // keep them apart; with the rule off, or asking for a fourth batch, they
  // merge when they are confirmed.
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d a(0, 0, 5), b(0.04, 0, 5);
  const auto run = [&](int keep_apart_batches) {
    ObjectMap::Options options = ConfirmAfter(3);
    options.keep_apart_batches = keep_apart_batches;
    ObjectMap map(options);
    for (uint64_t batch = 0; batch < 3; ++batch) {
      map.AddBatch(batch, batch + 1, pose, kCamera,
                   {MakeObject(pose, a, 100, 0.1), MakeObject(pose, b, 100, 0.1)});
    }
    return map.objects().size();
  };
  EXPECT_EQ(run(3), 2u);
  EXPECT_EQ(run(0), 1u);
  EXPECT_EQ(run(4), 1u);
}

TEST(ObjectMap, ASmallPartialCopyInsideALargeObjectMerges) {
  // A copy made of a string's top only: a tight cloud (radius 0.017 m) 0.1 m
  // from the whole string's centroid (radius 0.084 m). It lies inside the
  // large cloud, though farther than 2.5 x its own radius.
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d whole(0, 0, 5), top(0, -0.1, 5), other(0.5, 0, 5);
  ObjectMap map(ConfirmAfter(1));
  map.AddBatch(0, 1, pose, kCamera, {MakeObject(pose, whole, 400, 0.1)});
  map.AddBatch(1, 2, pose, kCamera,
               {MakeObject(pose, whole, 400, 0.1), MakeObject(pose, top, 20, 0.02),
                MakeObject(pose, other, 20, 0.02)});
  ASSERT_EQ(map.objects().size(), 2u);  // the top merged; the distinct one stays
  EXPECT_EQ(map.merged_ids().at(2), 1);
  ExpectNear(map.objects()[1].centroid_world, other);
}

TEST(ObjectMap, AnInflatedObjectDoesNotSwallowTheNextString) {
  // Two whole strings 0.7 m apart; one cloud is inflated by outliers to a
  // radius of 0.29 m (2.5 x that reaches past the other's centroid). The other
  // (radius 0.084 m) does not lie inside it: both stay.
  const Rigid3d pose = CameraAt(0.0);
  const Eigen::Vector3d inflated(0, 0, 5), next(0.7, 0, 5);
  ObjectMap map(ConfirmAfter(1));
  map.AddBatch(0, 1, pose, kCamera,
               {MakeObject(pose, inflated, 400, 0.35), MakeObject(pose, next, 400, 0.1)});
  ASSERT_EQ(map.objects().size(), 2u);
  EXPECT_TRUE(map.merged_ids().empty());
}

}  // namespace
}  // namespace ptisim::slam
