#pragma once
// Pinhole camera with OpenCV's radial-tangential distortion (k1 k2 p1 p2 k3).
// Pixel convention is OpenCV's: (0, 0) is the centre of the top-left pixel.
// The renderer casts rays through this model and SLAM projects through it, so
// a world point lands on the same pixel in both.

#include <optional>

#include <Eigen/Core>

namespace ptisim::slam {

struct Camera {
  int width = 640;                                          // pixels
  int height = 480;                                         // pixels
  double fx = 500.0;                                        // focal length, pixels
  double fy = 500.0;                                        // focal length, pixels
  double cx = 319.5;                                        // principal point, pixels
  double cy = 239.5;                                        // principal point, pixels
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;  // OpenCV distortion

  // A camera of the given size and horizontal field of view, principal point
  // at the image centre, no distortion.
  static Camera FromFov(int width, int height, double hfov_deg);

  // True when sizes and focal lengths are positive and finite.
  bool Check() const;
  bool HasDistortion() const {
    return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0;
  }

  // Applies distortion to a point on the normalised image plane (z = 1).
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;
  // Inverts Distort by Newton iterations; exact to ~1e-12 inside the image.
  Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted_normalized) const;

  // Pixel of a camera-frame point; nullopt when it is behind the camera.
  std::optional<Eigen::Vector2d> ImgFromCam(const Eigen::Vector3d& p_cam) const;
  // Point on the normalised plane (z = 1) whose projection is `pixel`.
  Eigen::Vector3d CamFromImg(const Eigen::Vector2d& pixel) const;
  // Undistorted pixel coordinates (same intrinsics, no distortion).
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  // True when the pixel lies inside the image (with a margin in pixels).
  bool InImage(const Eigen::Vector2d& pixel, double margin_px = 0.0) const {
    return pixel.x() >= -0.5 + margin_px && pixel.y() >= -0.5 + margin_px &&
           pixel.x() < width - 0.5 - margin_px && pixel.y() < height - 0.5 - margin_px;
  }
  // 3x3 intrinsic matrix K.
  Eigen::Matrix3d K() const;
  // The same camera for an image resized by `factor` (e.g. 0.5 halves it).
  Camera Scaled(double factor) const;
};

// The camera's focal length over the reference camera's, the camera of
// Section 4.1: 640 px wide with a 78 degree horizontal field of view. Rounded
// to 1e-6, so that the reference camera's factor is exactly 1.
double FocalScale(const Camera& camera);

// Pixel thresholds of the front end come in two kinds. Those that gate a
// reprojection error (chi-square tests, RANSAC and PnP thresholds) bound the
// keypoints' noise, which is a pixel's: they do not scale. Those that bound
// where a point is predicted to appear (search windows and radii) are set at
// the reference camera and bound an angular error plus that noise: they grow
// with the focal length by this factor, max(1, FocalScale), and never shrink,
// because below the reference the noise is what they cover. Measured on the
// default orbit at 800x600, with OrbExtractor's cells grown too: initialised
// at frame 40 instead of 546. With radii and cells scaled down as well, a 25 s
// orbit at 320x240 (System.TracksAShortOrbitAndClosesTheLoop) started at
// frame 67 instead of before 60 and missed its loop.
double SearchRadiusScale(const Camera& camera);

}  // namespace ptisim::slam
