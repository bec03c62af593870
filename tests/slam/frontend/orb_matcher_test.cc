#include "slam/frontend/orb_matcher.h"

#include <gtest/gtest.h>

#include <vector>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

// A grid of level-0 keypoints, each with its own random descriptor.
struct Scene {
  std::vector<Eigen::Vector2d> pixels;
  cv::Mat descriptors;
};

Scene GridScene(const Camera& camera, int step_px, uint64_t seed) {
  Scene scene;
  Rng rng(seed);
  for (int y = step_px; y < camera.height - step_px; y += step_px) {
    for (int x = step_px; x < camera.width - step_px; x += step_px)
      scene.pixels.emplace_back(x, y);
  }
  scene.descriptors.create(static_cast<int>(scene.pixels.size()), 32, CV_8U);
  for (int r = 0; r < scene.descriptors.rows; ++r) {
    for (int c = 0; c < 32; ++c)
      scene.descriptors.at<uint8_t>(r, c) = static_cast<uint8_t>(rng.UniformInt(0, 255));
  }
  return scene;
}

// The scene's keypoints moved by `shift`, with bits [first_bit, first_bit +
// bit_count) of every descriptor inverted: a later view of the same corners.
Features View(const Camera& camera, const Scene& scene, const Eigen::Vector2d& shift,
              int first_bit, int bit_count) {
  std::vector<cv::KeyPoint> keypoints;
  for (const Eigen::Vector2d& p : scene.pixels) {
    keypoints.emplace_back(static_cast<float>(p.x() + shift.x()),
                           static_cast<float>(p.y() + shift.y()), 31.0f, 0.0f, 50.0f, 0);
  }
  cv::Mat descriptors = scene.descriptors.clone();
  for (int r = 0; r < descriptors.rows; ++r) {
    for (int bit = first_bit; bit < first_bit + bit_count; ++bit)
      descriptors.at<uint8_t>(r, bit / 8) ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  return Features::From(std::move(keypoints), descriptors, camera,
                        ImageBounds::Of(camera));
}

int CountIdentityMatches(const std::vector<int>& matches) {
  int count = 0;
  for (size_t i = 0; i < matches.size(); ++i) count += matches[i] == static_cast<int>(i);
  return count;
}

OrbMatcher InitMatcher(const Camera& camera) {
  return OrbMatcher(camera, ScalePyramid::Make(8, 1.2), OrbMatcher::Options{0.9, true});
}

TEST(OrbMatcher, InitialisationWindowScalesWithTheFocalLength) {
  // A 150 px jump: outside a 100 px window at 640 px, inside it at 1280 px
  // (the same field of view: the same angle is twice the pixels).
  for (const int width : {640, 1280}) {
    const Camera camera = Camera::FromFov(width, width * 3 / 4, 78.0);
    const Scene scene = GridScene(camera, width / 8, 5);
    const Features first = View(camera, scene, {0, 0}, 0, 0);
    const Features moved = View(camera, scene, {150, 0}, 0, 10);
    std::vector<Eigen::Vector2d> predicted = first.pixels;
    const std::vector<int> matches =
        InitMatcher(camera).SearchForInitialization(first, moved, &predicted, 100.0);
    const int found = CountIdentityMatches(matches);
    if (width == 640) {
      EXPECT_EQ(found, 0);
    } else {
      EXPECT_EQ(found, first.size());
      // The predicted positions move to the matches.
      EXPECT_EQ(predicted[0], moved.pixels[0]);
    }
  }
}

// Projection searches: a grid of world points on a plane 4 m in front of a
// keyframe at the origin, each with its own random descriptor, observed by
// that keyframe; another image sees them from a known pose, its keypoints
// the exact projections in reverse order with 8 bits of each descriptor
// flipped. Right matches are known: keypoint j sees point `point_of[j]`.
struct ProjectionScene {
  Camera camera = Camera::FromFov(640, 480, 78.0);
  Map map{ScalePyramid::Make(8, 1.2)};
  KeyframeId source = kNoId;
  std::vector<PointId> points;  // world grid, in source keypoint order
  ProjectionScene();
};

ProjectionScene::ProjectionScene() {
  ProjectionScene& s = *this;
  Rng rng(11);
  std::vector<Eigen::Vector3d> world;
  for (int y = -4; y <= 4; ++y) {
    for (int x = -6; x <= 6; ++x) world.emplace_back(0.25 * x, 0.25 * y, 4.0);
  }
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors(static_cast<int>(world.size()), 32, CV_8U);
  for (size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector2d pixel = *ProjectUndistorted(s.camera, world[i]);
    keypoints.emplace_back(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()),
                           31.0f, 0.0f, 50.0f, 0);
    for (int c = 0; c < 32; ++c)
      descriptors.at<uint8_t>(static_cast<int>(i), c) =
          static_cast<uint8_t>(rng.UniformInt(0, 255));
  }
  Keyframe kf;
  kf.features = Features::From(std::move(keypoints), descriptors, s.camera,
                               ImageBounds::Of(s.camera));
  kf.points.assign(world.size(), kNoId);
  s.source = s.map.AddKeyframe(std::move(kf)).id;
  for (size_t i = 0; i < world.size(); ++i) {
    const PointId id = s.map.AddPoint(world[i], s.source).id;
    s.map.AddObservation(id, s.source, static_cast<int>(i));
    s.map.UpdatePointStatistics(id);
    s.points.push_back(id);
  }
}

// The scene's points as seen through `cam_from_world` (a similarity: its
// scale applies), in reverse order, descriptors 8 bits off; `point_of` gets
// the right point of each keypoint.
Features SeenFrom(const ProjectionScene& s, const Sim3d& cam_from_world,
                  std::vector<PointId>* point_of) {
  const Features& source = s.map.keyframe(s.source)->features;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  point_of->clear();
  for (size_t n = s.points.size(); n-- > 0;) {
    const MapPoint* p = s.map.point(s.points[n]);
    const Eigen::Vector2d pixel =
        *ProjectUndistorted(s.camera, cam_from_world * p->position);
    keypoints.emplace_back(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()),
                           31.0f, 0.0f, 50.0f, 0);
    cv::Mat row = source.descriptors.row(static_cast<int>(n)).clone();
    row.at<uint8_t>(0, static_cast<int>(n % 32)) ^= 0xFF;
    descriptors.push_back(row);
    point_of->push_back(s.points[n]);
  }
  return Features::From(std::move(keypoints), descriptors, s.camera,
                        ImageBounds::Of(s.camera));
}

// 0.2 m to the side of the source keyframe, turned 2 degrees towards the
// points: 20 px of motion on the image.
Rigid3d MovedCamFromWorld() {
  const Rigid3d world_from_cam(Eigen::Quaterniond(Eigen::AngleAxisd(
                                   -2.0 * M_PI / 180.0, Eigen::Vector3d::UnitY())),
                               Eigen::Vector3d(0.2, 0.0, 0.0));
  return world_from_cam.Inverse();
}

Sim3d ToSim3(const Rigid3d& t) { return Sim3d(1.0, t.rotation, t.translation); }

OrbMatcher TrackingMatcher(const ProjectionScene& s) {
  return OrbMatcher(s.camera, s.map.pyramid(), OrbMatcher::Options{});
}

TEST(OrbMatcher, ProjectionOfTheLastFrameFindsEveryPointAtItsKeypoint) {
  const ProjectionScene s;
  std::vector<PointId> point_of;
  const Features current = SeenFrom(s, ToSim3(MovedCamFromWorld()), &point_of);
  const Keyframe& last = *s.map.keyframe(s.source);
  const std::vector<bool> no_outliers(last.points.size(), false);
  std::vector<PointId> last_points = s.points;
  // With the right pose every point lands on its keypoint.
  std::vector<PointId> matches(point_of.size(), kNoId);
  const int found = TrackingMatcher(s).SearchByProjection(
      s.map, MatchImage{&current, MovedCamFromWorld(), &matches}, last.features,
      last_points, no_outliers, 15.0);
  EXPECT_EQ(found, static_cast<int>(point_of.size()));
  EXPECT_EQ(matches, point_of);
  // A predicted pose 0.3 m off moves the projections 30 px (f = 395 px at
  // 4 m), twice the 15 px window: nothing is found (every other keypoint is
  // at least 25 px away and looks nothing like the point).
  Rigid3d off = MovedCamFromWorld();
  off.translation.x() += 0.3;
  matches.assign(point_of.size(), kNoId);
  EXPECT_EQ(TrackingMatcher(s).SearchByProjection(
                s.map, MatchImage{&current, off, &matches}, last.features, last_points,
                no_outliers, 15.0),
            0);
}

// Loop closing: the points projected through a similarity whose scale
// matters (the image is of the scaled world); keypoints already matched and
// points already placed are left alone.
TEST(OrbMatcher, SimilarityProjectionFillsOnlyTheUnmatchedKeypoints) {
  const ProjectionScene s;
  const Rigid3d rigid = MovedCamFromWorld();
  // The rigid camera looking at the world scaled by 1.5 about the origin.
  const Sim3d cam_from_world(1.5, rigid.rotation, rigid.translation);
  std::vector<PointId> point_of;
  const Features image = SeenFrom(s, cam_from_world, &point_of);
  std::vector<PointId> matches(point_of.size(), kNoId);
  matches[0] = point_of[0];  // already matched right
  matches[1] = point_of[2];  // already matched (wrongly): kept, and point_of[2] placed
  const OrbMatcher matcher(s.camera, s.map.pyramid(), OrbMatcher::Options{0.75, true});
  const int found = matcher.SearchBySim3Projection(s.map, image, cam_from_world, s.points,
                                                   &matches, 10.0);
  EXPECT_EQ(found, static_cast<int>(point_of.size()) - 3);
  EXPECT_EQ(matches[0], point_of[0]);
  EXPECT_EQ(matches[1], point_of[2]);
  EXPECT_EQ(matches[2], kNoId);
  for (size_t j = 3; j < matches.size(); ++j) EXPECT_EQ(matches[j], point_of[j]) << j;
  // Through the rigid pose (scale ignored) they land where a camera 0.2 m
  // instead of 0.13 m from the origin sees them: 0.067 m x 395 px / 4 m =
  // 6.6 px off, outside a 2 px window (the next keypoint is 24 px away).
  std::vector<PointId> rigid_matches(point_of.size(), kNoId);
  EXPECT_EQ(matcher.SearchBySim3Projection(s.map, image, ToSim3(rigid), s.points,
                                           &rigid_matches, 2.0),
            0);
}

// Fusion through a corrected pose: a keyframe whose keypoints hold
// duplicates of the projected points (and some none) ends with the
// projected points at every keypoint, the duplicates merged away.
TEST(OrbMatcher, FuseMergesDuplicatesAndAddsViewsThroughTheGivenPose) {
  ProjectionScene s;
  std::vector<PointId> point_of;
  const Features image = SeenFrom(s, ToSim3(MovedCamFromWorld()), &point_of);
  Keyframe kf;
  kf.features = image;
  kf.points.assign(point_of.size(), kNoId);
  // Its stored pose is wrong (as before a loop correction): Fuse must use
  // the one given.
  kf.cam_from_world.translation.x() = 1.0;
  const KeyframeId target = s.map.AddKeyframe(std::move(kf)).id;
  std::vector<PointId> duplicates;
  for (size_t j = 0; j < point_of.size(); j += 2) {
    const Eigen::Vector3d position = s.map.point(point_of[j])->position;
    const PointId d = s.map.AddPoint(position, target).id;
    s.map.AddObservation(d, target, static_cast<int>(j));
    s.map.UpdatePointStatistics(d);
    duplicates.push_back(d);
  }
  const Sim3d corrected = ToSim3(MovedCamFromWorld());
  const int fused = TrackingMatcher(s).Fuse(&s.map, target, s.points, 4.0, &corrected,
                                            /*prefer_incoming=*/true);
  EXPECT_EQ(fused, static_cast<int>(point_of.size()));
  EXPECT_EQ(s.map.keyframe(target)->points, point_of);
  for (PointId d : duplicates) EXPECT_EQ(s.map.point(d), nullptr);
  for (size_t j = 0; j < point_of.size(); ++j)
    EXPECT_EQ(s.map.point(point_of[j])->observations.at(target), static_cast<int>(j));
}

}  // namespace
}  // namespace ptisim::slam
