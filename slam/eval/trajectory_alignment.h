#pragma once
// Aligning an estimated trajectory to the truth before measuring its error:
// none, rigid (SE(3)) or similarity (Sim(3), for monocular SLAM whose map
// scale is arbitrary), by Umeyama's closed form on matched positions.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slam/core/transform.h"

namespace ptisim::slam {

// How the estimate is brought into the truth's frame before comparing.
enum class Alignment {
  kNone,  // compare as given
  kSe3,   // best rotation and translation
  kSim3,  // best rotation, translation and scale
};

// "none", "se3" or "sim3".
const char* AlignmentName(Alignment alignment);
// {"none", "se3", "sim3"}.
std::vector<std::string> AlignmentNames();
// Parses one of AlignmentNames(); throws InputError naming `field` for other text.
Alignment ParseAlignment(const std::string& text, const std::string& field = "alignment");

// Minimum matched points AlignPositions needs for se3 and sim3.
constexpr int kMinAlignmentPoints = 3;

// truth_from_estimate minimising sum |truth_i - T * estimate_i|^2 over the
// transforms `alignment` allows (Eigen::umeyama). kNone gives the identity.
// For se3/sim3 returns nullopt when there are fewer than 3 points or the
// estimate points are (nearly) collinear, so the rotation is undetermined.
// `estimate` and `truth` must have the same size (checked).
std::optional<Sim3d> AlignPositions(const std::vector<Eigen::Vector3d>& estimate,
                                    const std::vector<Eigen::Vector3d>& truth,
                                    Alignment alignment);

}  // namespace ptisim::slam
