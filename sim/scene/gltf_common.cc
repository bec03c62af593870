#include "sim/scene/gltf_common.h"

#include "slam/core/error.h"

namespace ptisim::sim::gltf {

Eigen::Matrix3d GltfFromEnu() {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return r;
}

[[noreturn]] void Fail(const std::string& path, const std::string& field,
                       const std::string& what) {
  throw slam::InputError(slam::InputLocation{path, 0, 0, field}, what);
}

}  // namespace ptisim::sim::gltf
