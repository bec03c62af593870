#pragma once
// Exponential and logarithm maps of the similarity group Sim(3) and of SO(3).
// A tangent vector is xi = (omega, u, sigma): rotation vector (rad),
// translation part and log-scale, the order of Strasdat et al., "Scale Drift-
// Aware Large Scale Monocular SLAM" (RSS 2010), Sec. III-B, which ORB-SLAM's
// essential graph uses. exp(xi) = (s = e^sigma, R = exp(omega), t = W u) with
// W = integral_0^1 e^(sigma tau) exp(tau [omega]x) dtau.
//
// The templates are written for double and for ceres::Jet (the pose graph
// differentiates through Sim3Log); every branch is smooth on its domain and
// no square root is taken of a value that may be zero.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "slam/core/transform.h"

namespace ptisim::slam {

using Vector7d = Eigen::Matrix<double, 7, 1>;

// Rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion.
template <typename T>
Eigen::Matrix<T, 3, 1> RotationLog(const Eigen::Quaternion<T>& q) {
  using std::atan2;
  using std::sqrt;
  const Eigen::Matrix<T, 3, 1> v = q.vec();
  const T w = q.w();
  const T sin_half_sq = v.squaredNorm();
  // omega = (2 * half_angle / sin(half_angle)) * v; for a small angle use the
  // series 2 atan(s / w) / s = (2 / w) (1 - s^2 / (3 w^2)) + O(s^4), which is
  // also right for w < 0 (the equivalent quaternion -q).
  if (sin_half_sq < T(1e-8)) {
    return (T(2) / w * (T(1) - sin_half_sq / (T(3) * w * w))) * v;
  }
  const T sin_half = sqrt(sin_half_sq);
  const T half_angle = w < T(0) ? atan2(-sin_half, -w) : atan2(sin_half, w);
  return (T(2) * half_angle / sin_half) * v;
}

// Unit quaternion of a rotation vector (rad).
template <typename T>
Eigen::Quaternion<T> RotationExp(const Eigen::Matrix<T, 3, 1>& omega) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = omega.squaredNorm();
  if (theta_sq < T(1e-16)) {
    // sin(theta/2)/theta = 1/2 - theta^2/48 + O(theta^4).
    const Eigen::Matrix<T, 3, 1> v = (T(0.5) - theta_sq / T(48)) * omega;
    return Eigen::Quaternion<T>(T(1) - theta_sq / T(8), v.x(), v.y(), v.z());
  }
  const T theta = sqrt(theta_sq);
  const Eigen::Matrix<T, 3, 1> v = (sin(theta / T(2)) / theta) * omega;
  return Eigen::Quaternion<T>(cos(theta / T(2)), v.x(), v.y(), v.z());
}

// The matrix W(omega, sigma) with t = W u in exp(xi) (see the file comment).
template <typename T>
Eigen::Matrix<T, 3, 3> Sim3TranslationMatrix(const Eigen::Matrix<T, 3, 1>& omega,
                                             const T& sigma) {
  using std::abs;
  using std::cos;
  using std::exp;
  using std::sin;
  using std::sqrt;
  // W = A [omega]x + B [omega]x^2 + C I, with
  //   C = int e^(s t) dt,  A = int e^(s t) sin(th t) dt / th,
  //   B = int e^(s t) (1 - cos(th t)) dt / th^2   (t over [0, 1]).
  // Power series in sigma where the closed forms cancel catastrophically.
  constexpr int kSeriesTerms = 12;
  constexpr double kSeriesSigma = 0.1;
  const bool small_sigma = abs(sigma) < T(kSeriesSigma);
  T C;
  if (small_sigma) {
    // C = sum_k sigma^k / (k + 1)!.
    C = T(0);
    T term(1);  // sigma^k / k!
    for (int k = 0; k < kSeriesTerms; ++k) {
      C += term / T(k + 1);
      term *= sigma / T(k + 1);
    }
  } else {
    C = (exp(sigma) - T(1)) / sigma;
  }
  const T theta_sq = omega.squaredNorm();
  T A, B;
  if (theta_sq < T(1e-10)) {
    // theta -> 0: A = int t e^(s t) dt, B = int (t^2 / 2) e^(s t) dt.
    if (small_sigma) {
      A = T(0);
      B = T(0);
      T term(1);  // sigma^k / k!
      for (int k = 0; k < kSeriesTerms; ++k) {
        A += term / T(k + 2);
        B += term / T(2 * (k + 3));
        term *= sigma / T(k + 1);
      }
    } else {
      const T s = exp(sigma);
      A = ((sigma - T(1)) * s + T(1)) / (sigma * sigma);
      B = (s * (T(0.5) * sigma * sigma - sigma + T(1)) - T(1)) / (sigma * sigma * sigma);
    }
  } else {
    // With a = s sin(th), b = s cos(th), c = th^2 + sigma^2 the integrals are
    // A = (a sigma + (1 - b) th) / (th c), B = (C - ((b - 1) sigma + a th) / c) / th^2.
    // 1 - b is formed as s (1 - cos th) - (s - 1) = 2 s sin^2(th/2) - sigma C,
    // which keeps A accurate when both th and sigma are small.
    const T theta = sqrt(theta_sq);
    const T s = exp(sigma);
    const T sin_theta = sin(theta);
    const T sin_half = sin(theta / T(2));
    const T one_minus_b = T(2) * s * sin_half * sin_half - sigma * C;
    const T c = theta_sq + sigma * sigma;
    A = (s * sin_theta * sigma + one_minus_b * theta) / (theta * c);
    B = (C - (s * sin_theta * theta - one_minus_b * sigma) / c) / theta_sq;
  }
  Eigen::Matrix<T, 3, 3> omega_hat;
  omega_hat << T(0), -omega.z(), omega.y(),  //
      omega.z(), T(0), -omega.x(),           //
      -omega.y(), omega.x(), T(0);
  return A * omega_hat + B * (omega_hat * omega_hat) +
         C * Eigen::Matrix<T, 3, 3>::Identity();
}

// Logarithm (omega, u, sigma) of the similarity (e^log_scale, rotation,
// translation). `rotation` must be a unit quaternion.
template <typename T>
Eigen::Matrix<T, 7, 1> Sim3Log(const T& log_scale, const Eigen::Quaternion<T>& rotation,
                               const Eigen::Matrix<T, 3, 1>& translation) {
  const Eigen::Matrix<T, 3, 1> omega = RotationLog(rotation);
  const Eigen::Matrix<T, 3, 3> w = Sim3TranslationMatrix(omega, log_scale);
  Eigen::Matrix<T, 7, 1> xi;
  xi.template head<3>() = omega;
  xi.template segment<3>(3) = w.inverse() * translation;
  xi(6) = log_scale;
  return xi;
}

// Logarithm of a similarity (scale > 0).
Vector7d Sim3Log(const Sim3d& sim3);
// Exponential of a tangent vector (omega, u, sigma).
Sim3d Sim3Exp(const Vector7d& xi);

}  // namespace ptisim::slam
