#include "slam/optim/sim3_lie.h"

#include <cmath>

#include "slam/core/check.h"

namespace ptisim::slam {

Vector7d Sim3Log(const Sim3d& sim3) {
  PTISIM_CHECK(sim3.scale > 0.0) << "Sim3Log: scale " << sim3.scale;
  return Sim3Log(std::log(sim3.scale), sim3.rotation.normalized(), sim3.translation);
}

Sim3d Sim3Exp(const Vector7d& xi) {
  const Eigen::Vector3d omega = xi.head<3>();
  const Eigen::Matrix3d w = Sim3TranslationMatrix(omega, xi(6));
  return Sim3d(std::exp(xi(6)), RotationExp(omega), w * xi.segment<3>(3));
}

}  // namespace ptisim::slam
