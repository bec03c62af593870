#pragma once
// Descriptor matching for tracking, mapping and loop closing (ORB-SLAM's
// ORBmatcher, without its globals): by projection of map points into an
// image, by bag-of-words vocabulary node, by window for initialisation, along
// epipolar lines for triangulation, and point fusion. All searches take the
// map already locked by the caller.

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "slam/core/camera.h"
#include "slam/core/hamming.h"
#include "slam/core/transform.h"
#include "slam/map/map.h"

namespace ptisim::slam {

constexpr int kMatchThresholdLow = 50;    // Hamming distance of a confident match
constexpr int kMatchThresholdHigh = 100;  // Hamming distance of an acceptable match

// Hamming distance between two 32-byte ORB descriptors (CV_8U rows).
inline int DescriptorDistance(const cv::Mat& a, const cv::Mat& b) {
  return HammingDistance256(a.ptr<uint8_t>(), b.ptr<uint8_t>());
}
// The same between rows of two descriptor matrices, without building a
// cv::Mat header per row (the matcher's inner loops call this).
inline int DescriptorDistance(const cv::Mat& descriptors_a, int row_a,
                              const cv::Mat& descriptors_b, int row_b) {
  return HammingDistance256(descriptors_a.ptr<uint8_t>(row_a),
                            descriptors_b.ptr<uint8_t>(row_b));
}

// An image taking part in a search: its features, pose and per-keypoint points.
struct MatchImage {
  const Features* features = nullptr;
  Rigid3d cam_from_world;
  std::vector<PointId>* points = nullptr;  // matches are written here
};

class OrbMatcher {
 public:
  struct Options {
    double nn_ratio = 0.6;          // best / second-best distance ratio
    bool check_orientation = true;  // rotation-consistency histogram
  };

  OrbMatcher(const Camera& camera, const ScalePyramid& pyramid, const Options& options)
      : camera_(camera),
        bounds_(ImageBounds::Of(camera)),
        pyramid_(pyramid),
        options_(options),
        radius_scale_(SearchRadiusScale(camera)) {}

  // Initialisation: keypoints of `f1` searched at their own level in `f2` within a
  // `window_px` (x SearchRadiusScale) square around `predicted` (their previous match
  // positions). Returns per keypoint of f1 the index in f2 or -1; updates `predicted`.
  std::vector<int> SearchForInitialization(const Features& f1, const Features& f2,
                                           std::vector<Eigen::Vector2d>* predicted,
                                           double window_px) const;

  // Tracking: the last frame's matched points projected into `current`
  // (pose already predicted), searched within radius_px * level scale (all
  // radii below are at the reference camera, x SearchRadiusScale).
  int SearchByProjection(const Map& map, const MatchImage& current,
                         const Features& last_features,
                         const std::vector<PointId>& last_points,
                         const std::vector<bool>& last_outlier, double radius_px) const;

  // Tracking the local map: `candidates` projected into `current`, skipping
  // keypoints already matched. `radius_factor` scales the search window.
  int SearchLocalPoints(Map* map, const MatchImage& current,
                        const std::vector<PointId>& candidates,
                        double radius_factor) const;

  // Matches a keyframe's points to an image's keypoints through their shared
  // vocabulary nodes. Both must have bag-of-words vectors.
  int SearchByBow(const Map& map, const Keyframe& keyframe,
                  const MatchImage& image) const;

  // Point-to-point matches between two keyframes by vocabulary node (loop
  // closing): returns per keypoint of kf1 the point of kf2 matched, or kNoId.
  std::vector<PointId> SearchByBow(const Map& map, const Keyframe& kf1,
                                   const Keyframe& kf2) const;

  // Pairs (i1, i2) of unmatched keypoints consistent with the epipolar
  // geometry between kf1 and kf2, for triangulation.
  std::vector<std::pair<int, int>> SearchForTriangulation(const Keyframe& kf1,
                                                          const Keyframe& kf2) const;

  // Projects `points` into `keyframe`: where a keypoint already has a point
  // they are merged (the one with more views kept), otherwise the point gains
  // a view. Returns the number of fusions. `cam_from_world` overrides the pose
  // when given (loop closing fuses through the corrected pose).
  // `prefer_incoming` keeps the projected point on conflicts (loop fusion).
  int Fuse(Map* map, KeyframeId keyframe, const std::vector<PointId>& points,
           double radius_px, const Sim3d* cam_from_world = nullptr,
           bool prefer_incoming = false) const;

  // Loop closing: points projected into `image` through the similarity
  // cam_from_world (scale applied), filling unmatched keypoints only.
  int SearchBySim3Projection(const Map& map, const Features& features,
                             const Sim3d& cam_from_world,
                             const std::vector<PointId>& points,
                             std::vector<PointId>* matches, double radius_px) const;

  // Keeps only matches whose keypoint-orientation change falls in the three
  // dominant histogram bins (30 bins); returns a keep flag per input.
  static std::vector<bool> RotationConsistent(
      const std::vector<float>& angle_changes_deg);

 private:
  Camera camera_;
  ImageBounds bounds_;
  ScalePyramid pyramid_;
  Options options_;
  // A search radius at `level`: `radius_px` at the reference camera, grown
  // with this camera (radius_scale_) and the level's scale.
  double SearchRadius(double radius_px, int level) const {
    return radius_scale_ * radius_px * pyramid_.scale[static_cast<size_t>(level)];
  }

  // Where a map point would be found through the similarity cam_from_world,
  // whose camera centre is `center`: its pixel, the pyramid level its
  // distance predicts and the search radius there for `radius_px`. None when
  // it projects outside the image, lies outside its scale-invariance range or
  // is seen more than 60 degrees off its normal (ORB-SLAM's frustum test).
  // Fuse and SearchBySim3Projection share it.
  struct Sighting {
    Eigen::Vector2d pixel;
    int level = 0;
    double radius_px = 0.0;
  };
  std::optional<Sighting> Sight(const MapPoint& point, const Sim3d& cam_from_world,
                                const Eigen::Vector3d& center, double radius_px) const;

  // Every search window and radius given to a search is at the reference
  // camera and is multiplied by this (SearchRadiusScale); descriptor and
  // reprojection gates are not.
  double radius_scale_;
};

// Pixel of a camera-frame point through the pinhole part of `camera`
// (undistorted pixels), or nullopt when behind the camera.
inline std::optional<Eigen::Vector2d> ProjectUndistorted(const Camera& camera,
                                                         const Eigen::Vector3d& p_cam) {
  if (p_cam.z() <= 0.0) return std::nullopt;
  return Eigen::Vector2d(camera.fx * p_cam.x() / p_cam.z() + camera.cx,
                         camera.fy * p_cam.y() / p_cam.z() + camera.cy);
}

}  // namespace ptisim::slam
