#pragma once
// Synthetic scenes for the slam/optim tests and benchmark: points in a box
// around the origin seen by cameras on an arc that look at it, with exact or
// noisy undistorted pixels and ORB-style octaves. Header-only, seeded.

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/core/camera.h"
#include "slam/core/random.h"
#include "slam/core/transform.h"
#include "tests/testing/random_draws.h"

namespace ptisim::slam::testing {

// One keypoint of the scene: point `point` seen by camera `camera`.
struct SyntheticObservation {
  int camera = 0;         // index into cam_from_world
  int point = 0;          // index into points_world
  Eigen::Vector2d pixel;  // undistorted pixel, noise included
  int octave = 0;         // pyramid level, sigma = 1.2^octave
  double inv_sigma2 = 1;  // 1 / 1.2^(2 * octave)
};

struct SyntheticScene {
  Camera camera;
  std::vector<Rigid3d> cam_from_world;
  std::vector<Eigen::Vector3d> points_world;
  std::vector<SyntheticObservation> observations;
};

struct SyntheticSceneOptions {
  int num_cameras = 5;         // on an arc of `arc_deg` at `radius_m` from the origin
  int num_points = 300;        // uniform in a box of half-size `half_extent_m`
  double radius_m = 8.0;       // camera distance to the origin
  double arc_deg = 40.0;       // arc spanned by the cameras
  double half_extent_m = 2.0;  // half-size of the point box
  double noise_px = 0.0;       // pixel noise at octave 0 (scaled by 1.2^octave)
  int max_octave = 7;          // octaves drawn uniformly in [0, max_octave]
  uint64_t seed = 1;
};

// Sigma^2 of an ORB octave (scale factor 1.2).
inline double OctaveSigma2(int octave) { return std::pow(1.2, 2 * octave); }

inline SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& o) {
  Rng rng(o.seed);
  SyntheticScene scene;
  scene.camera = Camera::FromFov(640, 480, 70.0);
  for (int c = 0; c < o.num_cameras; ++c) {
    const double a = (o.num_cameras > 1 ? c / (o.num_cameras - 1.0) - 0.5 : 0.0) *
                     o.arc_deg * M_PI / 180.0;
    const Eigen::Vector3d eye(o.radius_m * std::cos(a), o.radius_m * std::sin(a),
                              0.5 + 0.1 * c);
    scene.cam_from_world.push_back(LookAt(eye, Eigen::Vector3d::Zero()).Inverse());
  }
  for (int p = 0; p < o.num_points; ++p) {
    scene.points_world.push_back(
        ptisim::testing::DrawLastFirst<3>([&] { return rng.Uniform(-1, 1); }) *
        o.half_extent_m);
  }
  for (int p = 0; p < o.num_points; ++p) {
    for (int c = 0; c < o.num_cameras; ++c) {
      const auto pixel =
          scene.camera.ImgFromCam(scene.cam_from_world[c] * scene.points_world[p]);
      if (!pixel || !scene.camera.InImage(*pixel, 1.0)) continue;
      SyntheticObservation obs;
      obs.camera = c;
      obs.point = p;
      obs.octave = static_cast<int>(rng.UniformInt(0, o.max_octave));
      obs.inv_sigma2 = 1.0 / OctaveSigma2(obs.octave);
      const double sigma_px = o.noise_px * std::pow(1.2, obs.octave);
      obs.pixel = *pixel + ptisim::testing::DrawLastFirst<2>(
                               [&] { return rng.Normal(0, sigma_px); });
      scene.observations.push_back(obs);
    }
  }
  return scene;
}

// A random rotation of `angle_rad` about a random axis.
inline Eigen::Quaterniond RandomRotation(double angle_rad, Rng* rng) {
  const Eigen::Vector3d axis =
      ptisim::testing::DrawLastFirst<3>([&] { return rng->Normal(); }).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis));
}

// `pose` moved by a rotation of `angle_rad` and a translation of `offset_m`,
// both in random directions.
inline Rigid3d Perturb(const Rigid3d& pose, double angle_rad, double offset_m, Rng* rng) {
  const Eigen::Vector3d dir =
      ptisim::testing::DrawLastFirst<3>([&] { return rng->Normal(); }).normalized();
  return Rigid3d(RandomRotation(angle_rad, rng) * pose.rotation,
                 pose.translation + offset_m * dir);
}

// Rotation angle between two poses (rad).
inline double RotationError(const Rigid3d& a, const Rigid3d& b) {
  return a.rotation.angularDistance(b.rotation);
}

}  // namespace ptisim::slam::testing
