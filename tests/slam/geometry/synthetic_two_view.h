#pragma once
// Synthetic matches of a known scene seen by two pinhole cameras, shared by
// the geometry tests: a 3-D point cloud or a plane in front of camera 1,
// projected into both images, with optional pixel noise and outliers.

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/core/camera.h"
#include "slam/core/random.h"
#include "slam/core/transform.h"
#include "slam/geometry/triangulation.h"
#include "tests/testing/random_draws.h"

namespace ptisim::slam::testing {

struct TwoViewScene {
  Camera camera;                             // 640x480, f = 500 px, no distortion
  Rigid3d cam2_from_cam1;                    // true motion
  std::vector<Eigen::Vector3d> points_cam1;  // true points (camera-1 frame)
  std::vector<Eigen::Vector2d> pixels1;      // observations in image 1
  std::vector<Eigen::Vector2d> pixels2;      // observations in image 2
  std::vector<bool> outlier;                 // pixels2 replaced by a random pixel
};

inline double DegToRad(double deg) { return deg * M_PI / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / M_PI; }

// cam2_from_cam1 for camera 2 at `center2_cam1` rotated by `angle_deg` about `axis`.
inline Rigid3d MotionFromCenter(const Eigen::Vector3d& center2_cam1, double angle_deg,
                                const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(DegToRad(angle_deg), axis.normalized()));
  return Rigid3d(r, -(r * center2_cam1));
}

// Ray of a uniform random pixel of image 1 (normalised plane, z = 1).
inline Eigen::Vector3d RandomRay(const Camera& camera, Rng* rng) {
  // y first, as gcc drew the arguments (tests/testing/random_draws.h).
  const double y = rng->Uniform(0.0, camera.height - 1.0);
  const double x = rng->Uniform(0.0, camera.width - 1.0);
  return UnprojectPinhole(camera, Eigen::Vector2d(x, y));
}

// Projects points kept while they fall inside both images, until `num_points`.
// `sample_point(rng)` returns a candidate in camera-1 coordinates.
template <typename SamplePoint>
TwoViewScene MakeTwoViewScene(const Rigid3d& cam2_from_cam1, int num_points,
                              const SamplePoint& sample_point, Rng* rng) {
  TwoViewScene scene;
  scene.cam2_from_cam1 = cam2_from_cam1;
  while (static_cast<int>(scene.points_cam1.size()) < num_points) {
    const Eigen::Vector3d p1 = sample_point(rng);
    const Eigen::Vector3d p2 = cam2_from_cam1 * p1;
    if (p1.z() <= 0.1 || p2.z() <= 0.1) continue;
    const Eigen::Vector2d u1 = ProjectPinhole(scene.camera, p1);
    const Eigen::Vector2d u2 = ProjectPinhole(scene.camera, p2);
    if (!scene.camera.InImage(u1) || !scene.camera.InImage(u2)) continue;
    scene.points_cam1.push_back(p1);
    scene.pixels1.push_back(u1);
    scene.pixels2.push_back(u2);
  }
  scene.outlier.assign(num_points, false);
  return scene;
}

// A cloud filling camera 1's view at depths [min_depth, max_depth].
inline TwoViewScene MakeCloudScene(const Rigid3d& cam2_from_cam1, int num_points,
                                   Rng* rng, double min_depth = 4.0,
                                   double max_depth = 10.0) {
  const Camera camera;
  return MakeTwoViewScene(
      cam2_from_cam1, num_points,
      // Explicit return type: an Eigen expression would outlive its operands.
      [&](Rng* r) -> Eigen::Vector3d {
        // The ray first, as gcc evaluated the operands (random_draws.h).
        const Eigen::Vector3d ray = RandomRay(camera, r);
        return r->Uniform(min_depth, max_depth) * ray;
      },
      rng);
}

// Points of the plane normal . p = distance (camera-1 frame) seen by camera 1.
inline TwoViewScene MakePlaneScene(const Rigid3d& cam2_from_cam1, int num_points,
                                   const Eigen::Vector3d& normal, double distance,
                                   Rng* rng) {
  const Camera camera;
  return MakeTwoViewScene(
      cam2_from_cam1, num_points,
      [&](Rng* r) -> Eigen::Vector3d {
        const Eigen::Vector3d ray = RandomRay(camera, r);
        const double denom = normal.dot(ray);
        if (std::abs(denom) < 1e-6) return Eigen::Vector3d(0, 0, -1);  // rejected
        return (distance / denom) * ray;
      },
      rng);
}

// Adds Gaussian noise of `sigma_px` to every pixel.
inline void AddPixelNoise(double sigma_px, Rng* rng, TwoViewScene* scene) {
  for (size_t i = 0; i < scene->pixels1.size(); ++i) {
    const auto noise = [&] { return rng->Normal(0, sigma_px); };
    scene->pixels1[i] += ptisim::testing::DrawLastFirst<2>(noise);
    scene->pixels2[i] += ptisim::testing::DrawLastFirst<2>(noise);
  }
}

// Replaces pixels2 of a `fraction` of the pairs by uniform random pixels.
inline void AddOutliers(double fraction, Rng* rng, TwoViewScene* scene) {
  for (size_t i = 0; i < scene->pixels2.size(); ++i) {
    if (rng->Uniform() >= fraction) continue;
    // y first, as gcc drew the arguments (tests/testing/random_draws.h).
    const double y = rng->Uniform(0.0, scene->camera.height - 1.0);
    const double x = rng->Uniform(0.0, scene->camera.width - 1.0);
    scene->pixels2[i] = Eigen::Vector2d(x, y);
    scene->outlier[i] = true;
  }
}

// Angle between two directions, degrees.
inline double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return RadToDeg(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
}

}  // namespace ptisim::slam::testing
