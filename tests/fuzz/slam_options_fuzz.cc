// Fuzzes the SLAM settings reader (slam::LoadSystemOptions, what
// `--slam-config` reads). It takes a path: the input is written to a file in
// the scratch folder first.

#include <string_view>

#include "slam/pipeline/system_options_io.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  const slam::SystemOptions options =
      slam::LoadSystemOptions(ScratchFile("slam.yaml", input), {});
  // slam::System's constructor PTISIM_CHECKs them: out-of-range values must
  // have been refused here, with a location.
  CheckPromise(options.Check(), "LoadSystemOptions returned options failing Check()");
}

}  // namespace ptisim::fuzz
