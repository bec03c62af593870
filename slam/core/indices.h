#pragma once
// Small index helpers shared by the RANSAC estimators.

#include <vector>

namespace ptisim::slam {

// Positions of the true entries of `flags`, in order (e.g. a RANSAC inlier mask
// turned into the indices a refit uses).
inline std::vector<int> TrueIndices(const std::vector<bool>& flags) {
  std::vector<int> indices;
  for (size_t i = 0; i < flags.size(); ++i) {
    if (flags[i]) indices.push_back(static_cast<int>(i));
  }
  return indices;
}

}  // namespace ptisim::slam
