#pragma once
// Random vectors drawn one component at a time, in a fixed order.
//
// Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()) leaves the order
// of the draws to the compiler (function arguments are unsequenced): gcc
// draws the last component first, clang the first. One seed made two scenes,
// and tests whose tolerances were set on gcc's failed under clang (the
// sanitizer build, tools/build-asan). Helpers draw the last component first,
// as gcc did, so that every gcc result stays bit for bit what it was.

#include <Eigen/Core>

namespace ptisim::testing {

// The vector of N values of `draw()`, the last component drawn first.
template <int N, typename Draw>
Eigen::Matrix<double, N, 1> DrawLastFirst(Draw&& draw) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = N - 1; i >= 0; --i) v[i] = draw();
  return v;
}

}  // namespace ptisim::testing
