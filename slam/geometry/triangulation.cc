#include "slam/geometry/triangulation.h"

#include <cmath>
#include <limits>

#include <Eigen/SVD>

namespace ptisim::slam {

Eigen::Vector2d ProjectPinhole(const Camera& camera, const Eigen::Vector3d& point_cam) {
  const double inv_z = 1.0 / point_cam.z();
  return {camera.fx * point_cam.x() * inv_z + camera.cx,
          camera.fy * point_cam.y() * inv_z + camera.cy};
}

Eigen::Vector3d UnprojectPinhole(const Camera& camera, const Eigen::Vector2d& pixel) {
  return {(pixel.x() - camera.cx) / camera.fx, (pixel.y() - camera.cy) / camera.fy, 1.0};
}

double SquaredReprojectionErrorPx2(const Camera& camera, const Eigen::Vector3d& point_cam,
                                   const Eigen::Vector2d& pixel) {
  if (!(point_cam.z() > 0.0)) return std::numeric_limits<double>::infinity();
  return (ProjectPinhole(camera, point_cam) - pixel).squaredNorm();
}

// Hartley & Zisserman, "Multiple View Geometry", 2nd ed., sec. 12.2 (linear
// triangulation): each view contributes two rows of r x (P X) = 0, written
// with the ray's z so that rays need not lie on the z = 1 plane.
std::optional<Eigen::Vector3d> TriangulatePoint(const Rigid3d& cam1_from_world,
                                                const Rigid3d& cam2_from_world,
                                                const Eigen::Vector3d& ray1,
                                                const Eigen::Vector3d& ray2) {
  const Eigen::Matrix<double, 3, 4> p1 = cam1_from_world.ToMatrix3x4();
  const Eigen::Matrix<double, 3, 4> p2 = cam2_from_world.ToMatrix3x4();
  Eigen::Matrix4d a;
  a.row(0) = ray1.x() * p1.row(2) - ray1.z() * p1.row(0);
  a.row(1) = ray1.y() * p1.row(2) - ray1.z() * p1.row(1);
  a.row(2) = ray2.x() * p2.row(2) - ray2.z() * p2.row(0);
  a.row(3) = ray2.y() * p2.row(2) - ray2.z() * p2.row(1);
  if (!a.allFinite()) return std::nullopt;
  // Unit rows make the singular values comparable across views and depths.
  for (int r = 0; r < 4; ++r) {
    const double norm = a.row(r).norm();
    if (norm < 1e-300) return std::nullopt;
    a.row(r) /= norm;
  }
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d& sv = svd.singularValues();
  // A null space of dimension >= 2 (rank <= 2): the two rays are one line
  // through a shared centre, every point on it fits.
  constexpr double kRankTolerance = 1e-12;
  if (!(sv(2) > kRankTolerance * sv(0))) return std::nullopt;
  const Eigen::Vector4d x = svd.matrixV().col(3);
  if (!(std::abs(x(3)) > kRankTolerance)) return std::nullopt;  // at infinity
  const Eigen::Vector3d point = x.head<3>() / x(3);
  if (!point.allFinite()) return std::nullopt;
  return point;
}

double ParallaxCosine(const Eigen::Vector3d& point_world,
                      const Eigen::Vector3d& center1_world,
                      const Eigen::Vector3d& center2_world) {
  const Eigen::Vector3d d1 = point_world - center1_world;
  const Eigen::Vector3d d2 = point_world - center2_world;
  const double norms = d1.norm() * d2.norm();
  if (!(norms > 0.0)) return 1.0;
  return d1.dot(d2) / norms;
}

bool CheckTwoViewPoint(const Camera& camera, const Rigid3d& cam1_from_world,
                       const Rigid3d& cam2_from_world, const Eigen::Vector3d& point_world,
                       const Eigen::Vector2d& pixel1, const Eigen::Vector2d& pixel2,
                       double sigma2_1_px2, double sigma2_2_px2, double chi2_threshold) {
  const Eigen::Vector3d point_cam1 = cam1_from_world * point_world;
  const Eigen::Vector3d point_cam2 = cam2_from_world * point_world;
  return SquaredReprojectionErrorPx2(camera, point_cam1, pixel1) <=
             chi2_threshold * sigma2_1_px2 &&
         SquaredReprojectionErrorPx2(camera, point_cam2, pixel2) <=
             chi2_threshold * sigma2_2_px2;
}

}  // namespace ptisim::slam
