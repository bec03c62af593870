#include "slam/geometry/two_view_models.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "slam/core/check.h"
#include "slam/geometry/triangulation.h"

namespace ptisim::slam {
namespace {

using RowMatrix9 = Eigen::Matrix<double, Eigen::Dynamic, 9>;

// Second-smallest singular value of the design matrix relative to the
// largest: below this the null space has dimension >= 2 and the model is not
// fixed by the data.
constexpr double kNullSpaceTolerance = 1e-9;

// Null vector of a DLT design matrix as a row-major 3x3 matrix; nullopt when
// the null space is not one-dimensional.
std::optional<Eigen::Matrix3d> NullSpaceMatrix(const RowMatrix9& a) {
  if (!a.allFinite()) return std::nullopt;
  const Eigen::JacobiSVD<RowMatrix9> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  if (sv.size() < 8 || !(sv(7) > kNullSpaceTolerance * sv(0))) return std::nullopt;
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  return m;
}

// m [x 1]^T, written out: Eigen's Homogeneous product is slow when not
// optimised (sanitizer builds) and this runs per pair per RANSAC draw.
Eigen::Vector3d TimesHomogeneous(const Eigen::Matrix3d& m, const Eigen::Vector2d& x) {
  return Eigen::Vector3d(m(0, 0) * x.x() + m(0, 1) * x.y() + m(0, 2),
                         m(1, 0) * x.x() + m(1, 1) * x.y() + m(1, 2),
                         m(2, 0) * x.x() + m(2, 1) * x.y() + m(2, 2));
}

// l . [x 1]
double DotHomogeneous(const Eigen::Vector3d& l, const Eigen::Vector2d& x) {
  return l.x() * x.x() + l.y() * x.y() + l.z();
}

// x' = H x in inhomogeneous pixels; nullopt when x maps to infinity.
std::optional<Eigen::Vector2d> Transfer(const Eigen::Matrix3d& h,
                                        const Eigen::Vector2d& x) {
  const Eigen::Vector3d y = TimesHomogeneous(h, x);
  if (!(std::abs(y.z()) > 1e-12)) return std::nullopt;
  return Eigen::Vector2d(y.x() / y.z(), y.y() / y.z());
}

// Squared distance of `x` to the line l (l . [x 1] = 0); +inf for a null line.
double SquaredLineDistance(const Eigen::Vector3d& l, const Eigen::Vector2d& x) {
  const double norm2 = l.head<2>().squaredNorm();
  if (!(norm2 > 0.0)) return std::numeric_limits<double>::infinity();
  const double num = DotHomogeneous(l, x);
  return num * num / norm2;
}

// Adds one image's gated residual to the score; false when outside the gate.
bool AddGated(double chi2, double gate, double score_gate, ModelScore* score) {
  if (!(chi2 <= gate)) return false;
  score->score += score_gate - chi2;
  return true;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Quaterniond QuaternionFromRotationVector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-15)
    return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z());
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

// Motion increment: rotation vector (left-multiplied) and a step of the unit
// translation in its tangent plane.
using Vector5d = Eigen::Matrix<double, 5, 1>;
Rigid3d Perturb(const Rigid3d& motion, const Vector5d& delta) {
  const Eigen::Vector3d& t = motion.translation;
  const Eigen::Vector3d b1 = t.unitOrthogonal();
  const Eigen::Vector3d b2 = t.cross(b1);
  return Rigid3d(QuaternionFromRotationVector(delta.head<3>()) * motion.rotation,
                 (t + delta(3) * b1 + delta(4) * b2).normalized());
}

double HuberCost(const Eigen::VectorXd& residuals, double threshold) {
  double cost = 0.0;
  for (Eigen::Index j = 0; j < residuals.size(); ++j) {
    const double a = std::abs(residuals(j));
    cost += a <= threshold ? 0.5 * a * a : threshold * (a - 0.5 * threshold);
  }
  return cost;
}

}  // namespace

Eigen::Matrix3d NormalizingTransform(const std::vector<Eigen::Vector2d>& pixels,
                                     const std::vector<int>& subset) {
  PTISIM_CHECK(!subset.empty());
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i : subset) centroid += pixels[i];
  centroid /= static_cast<double>(subset.size());
  double mean_distance = 0.0;
  for (int i : subset) mean_distance += (pixels[i] - centroid).norm();
  mean_distance /= static_cast<double>(subset.size());
  // Coincident points: keep a unit scale and let the DLT report degeneracy.
  const double s = mean_distance > 1e-12 ? std::sqrt(2.0) / mean_distance : 1.0;
  Eigen::Matrix3d t;
  t << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return t;
}

// Hartley & Zisserman, "Multiple View Geometry", 2nd ed., alg. 4.2
// (normalised DLT): two rows of q x (H p) = 0 per pair.
std::optional<Eigen::Matrix3d> EstimateHomography(
    const std::vector<Eigen::Vector2d>& pixels1,
    const std::vector<Eigen::Vector2d>& pixels2, const std::vector<int>& subset) {
  PTISIM_CHECK(subset.size() >= 4);
  const Eigen::Matrix3d t1 = NormalizingTransform(pixels1, subset);
  const Eigen::Matrix3d t2 = NormalizingTransform(pixels2, subset);
  RowMatrix9 a(2 * subset.size(), 9);
  for (size_t k = 0; k < subset.size(); ++k) {
    const Eigen::Vector3d p = TimesHomogeneous(t1, pixels1[subset[k]]);
    const Eigen::Vector3d q = TimesHomogeneous(t2, pixels2[subset[k]]);
    a.row(2 * k) << 0, 0, 0, -p.x(), -p.y(), -1, q.y() * p.x(), q.y() * p.y(), q.y();
    a.row(2 * k + 1) << p.x(), p.y(), 1, 0, 0, 0, -q.x() * p.x(), -q.x() * p.y(), -q.x();
  }
  const std::optional<Eigen::Matrix3d> hn = NullSpaceMatrix(a);
  if (!hn) return std::nullopt;
  Eigen::Matrix3d h = t2.inverse() * *hn * t1;
  h /= h.norm();
  if (!(std::abs(h.determinant()) > 1e-12) || !h.allFinite()) return std::nullopt;
  return h;
}

// Hartley & Zisserman, alg. 11.1 (normalised 8-point): linear solution of
// q^T F p = 0, then the closest rank-2 matrix in Frobenius norm.
std::optional<Eigen::Matrix3d> EstimateFundamental(
    const std::vector<Eigen::Vector2d>& pixels1,
    const std::vector<Eigen::Vector2d>& pixels2, const std::vector<int>& subset) {
  PTISIM_CHECK(subset.size() >= 8);
  const Eigen::Matrix3d t1 = NormalizingTransform(pixels1, subset);
  const Eigen::Matrix3d t2 = NormalizingTransform(pixels2, subset);
  RowMatrix9 a(subset.size(), 9);
  for (size_t k = 0; k < subset.size(); ++k) {
    const Eigen::Vector3d p = TimesHomogeneous(t1, pixels1[subset[k]]);
    const Eigen::Vector3d q = TimesHomogeneous(t2, pixels2[subset[k]]);
    a.row(k) << q.x() * p.x(), q.x() * p.y(), q.x(), q.y() * p.x(), q.y() * p.y(), q.y(),
        p.x(), p.y(), 1;
  }
  const std::optional<Eigen::Matrix3d> fn = NullSpaceMatrix(a);
  if (!fn) return std::nullopt;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(*fn,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sv = svd.singularValues();
  sv(2) = 0.0;
  const Eigen::Matrix3d fn2 = svd.matrixU() * sv.asDiagonal() * svd.matrixV().transpose();
  Eigen::Matrix3d f = t2.transpose() * fn2 * t1;
  f /= f.norm();
  if (!f.allFinite()) return std::nullopt;
  return f;
}

ModelScore ScoreHomography(const Eigen::Matrix3d& h21,
                           const std::vector<Eigen::Vector2d>& pixels1,
                           const std::vector<Eigen::Vector2d>& pixels2, double sigma_px) {
  PTISIM_CHECK(pixels1.size() == pixels2.size());
  ModelScore result;
  result.inlier.assign(pixels1.size(), false);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(h21);
  if (!lu.isInvertible()) return result;
  const Eigen::Matrix3d h12 = lu.inverse();
  const double inv_sigma2 = 1.0 / (sigma_px * sigma_px);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < pixels1.size(); ++i) {
    const std::optional<Eigen::Vector2d> x1_in_2 = Transfer(h21, pixels1[i]);
    const std::optional<Eigen::Vector2d> x2_in_1 = Transfer(h12, pixels2[i]);
    const double chi2_in_2 =
        x1_in_2 ? (*x1_in_2 - pixels2[i]).squaredNorm() * inv_sigma2 : kInf;
    const double chi2_in_1 =
        x2_in_1 ? (*x2_in_1 - pixels1[i]).squaredNorm() * inv_sigma2 : kInf;
    const bool in2 = AddGated(chi2_in_2, kChi2TwoDof95, kChi2TwoDof95, &result);
    const bool in1 = AddGated(chi2_in_1, kChi2TwoDof95, kChi2TwoDof95, &result);
    if (in1 && in2) {
      result.inlier[i] = true;
      ++result.num_inliers;
    }
  }
  return result;
}

ModelScore ScoreFundamental(const Eigen::Matrix3d& f21,
                            const std::vector<Eigen::Vector2d>& pixels1,
                            const std::vector<Eigen::Vector2d>& pixels2,
                            double sigma_px) {
  PTISIM_CHECK(pixels1.size() == pixels2.size());
  ModelScore result;
  result.inlier.assign(pixels1.size(), false);
  const double inv_sigma2 = 1.0 / (sigma_px * sigma_px);
  const Eigen::Matrix3d f12 = f21.transpose();
  for (size_t i = 0; i < pixels1.size(); ++i) {
    const Eigen::Vector3d line2 = TimesHomogeneous(f21, pixels1[i]);
    const Eigen::Vector3d line1 = TimesHomogeneous(f12, pixels2[i]);
    const double chi2_in_2 = SquaredLineDistance(line2, pixels2[i]) * inv_sigma2;
    const double chi2_in_1 = SquaredLineDistance(line1, pixels1[i]) * inv_sigma2;
    // Gated as 1 dof, scored as 2 dof so that F and H scores are comparable.
    const bool in2 = AddGated(chi2_in_2, kChi2OneDof95, kChi2TwoDof95, &result);
    const bool in1 = AddGated(chi2_in_1, kChi2OneDof95, kChi2TwoDof95, &result);
    if (in1 && in2) {
      result.inlier[i] = true;
      ++result.num_inliers;
    }
  }
  return result;
}

double SampsonErrorPx(const Eigen::Matrix3d& f21, const Eigen::Vector2d& pixel1,
                      const Eigen::Vector2d& pixel2) {
  const Eigen::Vector3d f_x1 = TimesHomogeneous(f21, pixel1);
  const Eigen::Vector3d ft_x2 = TimesHomogeneous(f21.transpose(), pixel2);
  const double denominator = f_x1.head<2>().squaredNorm() + ft_x2.head<2>().squaredNorm();
  if (!(denominator > 0.0)) return std::numeric_limits<double>::infinity();
  return DotHomogeneous(f_x1, pixel2) / std::sqrt(denominator);
}

Eigen::Matrix3d EssentialFromMotion(const Rigid3d& cam2_from_cam1) {
  return Skew(cam2_from_cam1.translation) * cam2_from_cam1.RotationMatrix();
}

Eigen::Matrix3d FundamentalFromMotion(const Rigid3d& cam2_from_cam1,
                                      const Eigen::Matrix3d& k) {
  const Eigen::Matrix3d k_inv = k.inverse();
  return k_inv.transpose() * EssentialFromMotion(cam2_from_cam1) * k_inv;
}

// Levenberg-Marquardt with central-difference Jacobians (5 columns) and
// Huber weights by iteratively reweighted least squares.
Rigid3d RefineRelativePose(const Rigid3d& cam2_from_cam1, const Eigen::Matrix3d& k,
                           const std::vector<Eigen::Vector2d>& pixels1,
                           const std::vector<Eigen::Vector2d>& pixels2,
                           const std::vector<int>& subset, double sigma_px,
                           int max_iterations) {
  Rigid3d motion(cam2_from_cam1.rotation, cam2_from_cam1.translation.normalized());
  if (subset.size() < 5 || !motion.translation.allFinite()) return motion;
  const double huber = std::sqrt(kChi2OneDof95) * sigma_px;
  const auto residuals = [&](const Rigid3d& m) {
    const Eigen::Matrix3d f21 = FundamentalFromMotion(m, k);
    Eigen::VectorXd r(subset.size());
    for (size_t j = 0; j < subset.size(); ++j) {
      r(j) = SampsonErrorPx(f21, pixels1[subset[j]], pixels2[subset[j]]);
    }
    return r;
  };
  Eigen::VectorXd r = residuals(motion);
  double cost = HuberCost(r, huber);
  double lambda = 1e-3;
  constexpr double kStep = 1e-6;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Eigen::Matrix<double, Eigen::Dynamic, 5> jacobian(subset.size(), 5);
    for (int p = 0; p < 5; ++p) {
      Vector5d delta = Vector5d::Zero();
      delta(p) = kStep;
      const Eigen::VectorXd plus = residuals(Perturb(motion, delta));
      const Eigen::VectorXd minus = residuals(Perturb(motion, -delta));
      jacobian.col(p) = (plus - minus) / (2.0 * kStep);
    }
    const Eigen::VectorXd weights = r.unaryExpr(
        [huber](double x) { return std::abs(x) <= huber ? 1.0 : huber / std::abs(x); });
    const Eigen::Matrix<double, 5, 5> jtwj =
        jacobian.transpose() * weights.asDiagonal() * jacobian;
    const Vector5d jtwr = jacobian.transpose() * weights.asDiagonal() * r;
    if (!jtwj.allFinite() || !jtwr.allFinite()) break;
    bool improved = false;
    Vector5d step = Vector5d::Zero();
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::Matrix<double, 5, 5> damped = jtwj;
      damped.diagonal() += lambda * jtwj.diagonal() + Vector5d::Constant(1e-12);
      step = -damped.ldlt().solve(jtwr);
      const Rigid3d candidate = Perturb(motion, step);
      const Eigen::VectorXd candidate_r = residuals(candidate);
      const double candidate_cost = HuberCost(candidate_r, huber);
      if (candidate_cost < cost) {
        motion = candidate;
        r = candidate_r;
        cost = candidate_cost;
        lambda = std::max(lambda * 0.1, 1e-12);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || step.norm() < 1e-12) break;
  }
  return motion;
}

// Faugeras & Lustman, "Motion and structure from motion in a piecewise planar
// environment", IJPRAI 1988, sec. 3: with A = K^-1 H K = d R + t n^T and its
// SVD U diag(d1, d2, d3) V^T, A' = diag(d1, d2, d3) = d' R' + t' n'^T where
// R = s U R' V^T, t = U t', n = V n', s = det U det V. Then d' = +-d2, R' is
// a rotation about e2 (or a reflection through it), and n' = (x1, 0, x3) with
// x1 = +-sqrt((d1^2 - d2^2) / (d1^2 - d3^2)), x3 = +-sqrt((d2^2 - d3^2) /
// (d1^2 - d3^2)): four sign pairs for each sign of d', eight hypotheses.
std::vector<Rigid3d> DecomposeHomography(const Eigen::Matrix3d& h21,
                                         const Eigen::Matrix3d& k) {
  const Eigen::Matrix3d a = k.inverse() * h21 * k;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d vt = svd.matrixV().transpose();
  const double s = u.determinant() * vt.determinant();
  const double d1 = svd.singularValues()(0);
  const double d2 = svd.singularValues()(1);
  const double d3 = svd.singularValues()(2);
  // d1 = d2 = d3: A is a scaled rotation (no translation, or a plane at
  // infinity) and the translation direction is undefined.
  if (!(d3 > 0.0) || d1 / d3 < 1.00001) return {};

  const double d1s = d1 * d1, d2s = d2 * d2, d3s = d3 * d3;
  const double x1_abs = std::sqrt(std::max(0.0, (d1s - d2s) / (d1s - d3s)));
  const double x3_abs = std::sqrt(std::max(0.0, (d2s - d3s) / (d1s - d3s)));
  const double root = std::sqrt(std::max(0.0, (d1s - d2s) * (d2s - d3s)));
  const double signs1[4] = {1, 1, -1, -1};
  const double signs3[4] = {1, -1, 1, -1};

  std::vector<Rigid3d> hypotheses;
  hypotheses.reserve(8);
  auto add = [&](const Eigen::Matrix3d& r_prime, const Eigen::Vector3d& t_prime) {
    const Eigen::Matrix3d r = s * u * r_prime * vt;
    const Eigen::Vector3d t = (u * t_prime).normalized();
    hypotheses.emplace_back(r, t);
  };
  // Case d' = d2: R' = rotation by theta about e2, t' = (d1 - d3)(x1, 0, -x3).
  const double cos_theta = (d2s + d1 * d3) / ((d1 + d3) * d2);
  for (int i = 0; i < 4; ++i) {
    const double x1 = signs1[i] * x1_abs, x3 = signs3[i] * x3_abs;
    const double sin_theta = signs1[i] * signs3[i] * root / ((d1 + d3) * d2);
    Eigen::Matrix3d r_prime;
    r_prime << cos_theta, 0, -sin_theta, 0, 1, 0, sin_theta, 0, cos_theta;
    add(r_prime, (d1 - d3) * Eigen::Vector3d(x1, 0, -x3));
  }
  // Case d' = -d2: R' = reflection-rotation by phi, t' = (d1 + d3)(x1, 0, x3).
  const double cos_phi = (d1 * d3 - d2s) / ((d1 - d3) * d2);
  for (int i = 0; i < 4; ++i) {
    const double x1 = signs1[i] * x1_abs, x3 = signs3[i] * x3_abs;
    const double sin_phi = signs1[i] * signs3[i] * root / ((d1 - d3) * d2);
    Eigen::Matrix3d r_prime;
    r_prime << cos_phi, 0, sin_phi, 0, -1, 0, sin_phi, 0, -cos_phi;
    add(r_prime, (d1 + d3) * Eigen::Vector3d(x1, 0, x3));
  }
  return hypotheses;
}

// Hartley & Zisserman, result 9.19: E = U diag(1, 1, 0) V^T gives
// R in {U W V^T, U W^T V^T} and t = +-u3.
std::vector<Rigid3d> DecomposeEssential(const Eigen::Matrix3d& e21) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(e21,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  Eigen::Matrix3d v = svd.matrixV();
  // E is defined up to sign, so flipping U or V keeps it an essential matrix
  // of the same motion while making both proper rotations.
  if (u.determinant() < 0) u = -u;
  if (v.determinant() < 0) v = -v;
  Eigen::Matrix3d w;
  w << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d r1 = u * w * v.transpose();
  const Eigen::Matrix3d r2 = u * w.transpose() * v.transpose();
  const Eigen::Vector3d t = u.col(2).normalized();
  return {Rigid3d(r1, t), Rigid3d(r1, -t), Rigid3d(r2, t), Rigid3d(r2, -t)};
}

}  // namespace ptisim::slam
