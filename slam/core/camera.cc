#include "slam/core/camera.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace ptisim::slam {

double FocalScale(const Camera& camera) {
  static const double kReferenceFx = Camera::FromFov(640, 480, 78.0).fx;
  return std::round(camera.fx / kReferenceFx * 1e6) / 1e6;
}

double SearchRadiusScale(const Camera& camera) {
  return std::max(1.0, FocalScale(camera));
}

Camera Camera::FromFov(int width, int height, double hfov_deg) {
  Camera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

bool Camera::Check() const {
  return width > 0 && height > 0 && std::isfinite(fx) && std::isfinite(fy) && fx > 0 &&
         fy > 0 && std::isfinite(cx) && std::isfinite(cy) && std::isfinite(k1) &&
         std::isfinite(k2) && std::isfinite(p1) && std::isfinite(p2) && std::isfinite(k3);
}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& n) const {
  const double x = n.x(), y = n.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& d) const {
  if (!HasDistortion()) return d;
  Eigen::Vector2d n = d;
  for (int iter = 0; iter < 30; ++iter) {
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // d radial / d r2
    Eigen::Matrix2d jac;
    jac(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    jac(0, 1) = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    jac(1, 0) = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    jac(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
    const Eigen::Vector2d residual = Distort(n) - d;
    const Eigen::Vector2d step = jac.inverse() * residual;
    n -= step;
    if (step.squaredNorm() < 1e-28) break;
  }
  return n;
}

std::optional<Eigen::Vector2d> Camera::ImgFromCam(const Eigen::Vector3d& p) const {
  if (p.z() <= 1e-12) return std::nullopt;
  const Eigen::Vector2d d = Distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

Eigen::Vector3d Camera::CamFromImg(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  const Eigen::Vector2d n = Undistort(d);
  return {n.x(), n.y(), 1.0};
}

Eigen::Vector2d Camera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d n = CamFromImg(pixel);
  return {fx * n.x() + cx, fy * n.y() + cy};
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Camera Camera::Scaled(double factor) const {
  Camera c = *this;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  c.fx *= factor;
  c.fy *= factor;
  // Pixel centres: continuous coordinate u + 0.5 scales, so cx + 0.5 does.
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  return c;
}

}  // namespace ptisim::slam
