#include "slam/optim/sim3_lie.h"

#include <cmath>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// W = int_0^1 e^(sigma t) exp(t [omega]x) dt by Simpson's rule (the truth).
Eigen::Matrix3d NumericW(const Eigen::Vector3d& omega, double sigma) {
  const int n = 2000;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const double weight = (k == 0 || k == n) ? 1 : (k % 2 == 1 ? 4 : 2);
    const Eigen::Matrix3d rotation =
        omega.norm() > 0
            ? Eigen::AngleAxisd(t * omega.norm(), omega.normalized()).toRotationMatrix()
            : Eigen::Matrix3d::Identity();
    sum += weight * std::exp(sigma * t) * rotation;
  }
  return sum / (3.0 * n);
}

TEST(Sim3TranslationMatrix, MatchesNumericIntegralAcrossBranches) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  // Angles and log-scales on both sides of the series / closed-form switches.
  for (double theta : {0.0, 1e-7, 0.99e-5, 1.01e-5, 1e-3, 0.5, 2.0, 3.1}) {
    for (double sigma : {0.0, 1e-9, -0.0999, 0.1001, -0.5, 1.2}) {
      const Eigen::Vector3d omega = theta * axis;
      const Eigen::Matrix3d w = Sim3TranslationMatrix(omega, sigma);
      EXPECT_LT((w - NumericW(omega, sigma)).norm(), 1e-11)
          << "theta " << theta << " sigma " << sigma;
    }
  }
}

TEST(Sim3TranslationMatrix, ReducesToSe3LeftJacobianWithoutScale) {
  const Eigen::Vector3d omega(0.3, -0.4, 0.2);
  const double t = omega.norm();
  const Eigen::Matrix3d expected =
      Eigen::Matrix3d::Identity() + (1 - std::cos(t)) / (t * t) * Hat(omega) +
      (t - std::sin(t)) / (t * t * t) * Hat(omega) * Hat(omega);
  EXPECT_LT((Sim3TranslationMatrix(omega, 0.0) - expected).norm(), 1e-15);
}

TEST(Sim3Log, ExpOfLogIsIdentityMap) {
  Rng rng(1);
  for (int k = 0; k < 200; ++k) {
    // Include tiny and near-pi rotations and scales near 1.
    const double angle =
        k % 4 == 0 ? 1e-9 * k : (k % 4 == 1 ? M_PI - 1e-6 : rng.Uniform(0, 3));
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const double scale = k % 3 == 0 ? 1.0 + 1e-10 * k : std::exp(rng.Uniform(-1, 1));
    const Sim3d s(scale, Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)),
                  Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) * 3.0);
    const Sim3d back = Sim3Exp(Sim3Log(s));
    EXPECT_NEAR(back.scale, s.scale, 1e-12 * s.scale);
    EXPECT_LT(back.rotation.angularDistance(s.rotation), 1e-9);
    EXPECT_LT((back.translation - s.translation).norm(), 1e-9) << "k " << k;
  }
}

TEST(Sim3Log, LogOfExpAndOfInverse) {
  Rng rng(2);
  for (int k = 0; k < 100; ++k) {
    Vector7d xi;
    for (int i = 0; i < 7; ++i) xi(i) = rng.Uniform(-1, 1);
    xi.head<3>() *= (k % 2 == 0 ? 1.5 : 1e-6);
    EXPECT_LT((Sim3Log(Sim3Exp(xi)) - xi).norm(), 1e-12);
    EXPECT_LT((Sim3Log(Sim3Exp(xi).Inverse()) + xi).norm(), 1e-12);
  }
}

TEST(Sim3Log, RotationLogTakesTheShortWayForNegativeW) {
  const Eigen::Vector3d omega(0.2, 0.1, -0.3);
  Eigen::Quaterniond q = RotationExp(omega);
  q.coeffs() *= -1.0;  // the same rotation
  EXPECT_LT((RotationLog(q) - omega).norm(), 1e-15);
}

TEST(Sim3Log, JetDerivativeAtIdentityIsIdentity) {
  // d log(exp(xi)) / d xi = I at xi = 0: the pose graph's Jacobian at a
  // consistent edge, through the small-angle and small-scale branches.
  using Jet = ceres::Jet<double, 7>;
  for (double offset : {0.0, 1e-8}) {
    Eigen::Matrix<Jet, 7, 1> xi;
    for (int i = 0; i < 7; ++i) xi(i) = Jet(offset, i);
    const Eigen::Matrix<Jet, 3, 1> omega = xi.head<3>();
    const Eigen::Matrix<Jet, 3, 1> t =
        Sim3TranslationMatrix(omega, xi(6)) * xi.segment<3>(3);
    const Eigen::Matrix<Jet, 7, 1> back = Sim3Log(xi(6), RotationExp(omega), t);
    for (int r = 0; r < 7; ++r) {
      EXPECT_TRUE(std::isfinite(back(r).a));
      for (int c = 0; c < 7; ++c) {
        EXPECT_NEAR(back(r).v(c), r == c ? 1.0 : 0.0, 1e-7) << r << "," << c;
      }
    }
  }
}

}  // namespace
}  // namespace ptisim::slam
