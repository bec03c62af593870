// Fuzzes the TUM trajectory reader (slam::ReadTumTrajectory: ground truth
// and estimates that `ptisim eval` compares). It takes a path: the input is
// written to a file in the scratch folder first.

#include <string_view>

#include "slam/core/sequence.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  slam::ReadTumTrajectory(ScratchFile("trajectory.txt", input));
}

}  // namespace ptisim::fuzz
