// Fuzzes the segmenter profile reader (sim::ReadSegmenterOptions on the
// mapping slam::YamlMap parses), as a segmenter file or section is read.

#include <string>
#include <string_view>

#include "sim/segmenter/segmenter_io.h"
#include "slam/core/yaml_reader.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  const sim::SimulatedSegmenter::Options options = sim::ReadSegmenterOptions(
      slam::YamlMap::Parse(std::string(input), "fuzz/segmenter.yaml"));
  // The segmenter refuses options failing Check() without naming a field:
  // the reader must have refused them first, naming it.
  CheckPromise(options.Check(), "ReadSegmenterOptions returned options failing Check()");
}

}  // namespace ptisim::fuzz
