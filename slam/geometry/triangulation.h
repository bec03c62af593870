#pragma once
// Two-view triangulation and the tests every triangulated point must pass:
// in front of both cameras and reprojecting onto its observations within a
// chi-square bound. Pixels are UNDISTORTED pinhole pixels (only K is used).

#include <optional>

#include <Eigen/Core>

#include "slam/core/camera.h"
#include "slam/core/transform.h"

namespace ptisim::slam {

// Chi-square quantiles used to gate squared, sigma-normalised residuals.
constexpr double kChi2OneDof95 = 3.841;  // 1 dof (point-to-line distance), 95 %
constexpr double kChi2TwoDof95 = 5.991;  // 2 dof (pixel residual), 95 %
constexpr double kChi2TwoDof99 = 9.210;  // 2 dof (pixel residual), 99 %

// Pinhole projection u = fx x/z + cx, v = fy y/z + cy, ignoring distortion.
// Divides by z whatever its sign; the caller checks depth.
Eigen::Vector2d ProjectPinhole(const Camera& camera, const Eigen::Vector3d& point_cam);

// Normalised-plane point K^-1 [u v 1] of an undistorted pixel (z = 1).
Eigen::Vector3d UnprojectPinhole(const Camera& camera, const Eigen::Vector2d& pixel);

// Squared distance (px^2) between the pinhole projection of `point_cam` and
// `pixel`; +infinity when the point is not in front of the camera (z <= 0).
double SquaredReprojectionErrorPx2(const Camera& camera, const Eigen::Vector3d& point_cam,
                                   const Eigen::Vector2d& pixel);

// World point seen along ray1 from camera 1 and ray2 from camera 2, by the
// linear DLT (SVD). Rays are camera-frame directions, normally the normalised
// plane point K^-1 [u v 1]. Returns nullopt when the rays do not fix a finite
// point (zero baseline along parallel rays, point at infinity, NaN input).
std::optional<Eigen::Vector3d> TriangulatePoint(const Rigid3d& cam1_from_world,
                                                const Rigid3d& cam2_from_world,
                                                const Eigen::Vector3d& ray1,
                                                const Eigen::Vector3d& ray2);

// Cosine of the angle at `point_world` between the rays to the two camera
// centres (1 means no parallax). Returns 1 when the point is at a centre.
double ParallaxCosine(const Eigen::Vector3d& point_world,
                      const Eigen::Vector3d& center1_world,
                      const Eigen::Vector3d& center2_world);

// True when `point_world` is in front of both cameras and reprojects onto
// pixel1 / pixel2 with squared error below chi2_threshold * sigma2 (px^2) in
// each image. sigma2_*_px2 is the keypoint variance (octave scale squared).
bool CheckTwoViewPoint(const Camera& camera, const Rigid3d& cam1_from_world,
                       const Rigid3d& cam2_from_world, const Eigen::Vector3d& point_world,
                       const Eigen::Vector2d& pixel1, const Eigen::Vector2d& pixel2,
                       double sigma2_1_px2, double sigma2_2_px2,
                       double chi2_threshold = kChi2TwoDof95);

}  // namespace ptisim::slam
