// Fuzzes the lighting file reader (sim::ParseLightingOptions, what
// `--lighting` reads), from text.

#include <string>
#include <string_view>

#include "sim/lighting/lighting.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  const sim::Lighting::Options options =
      sim::ParseLightingOptions(std::string(input), "fuzz/lighting.yaml");
  // Lighting refuses options failing Check() without a file and line: the
  // reader must have refused them first, naming them.
  CheckPromise(options.Check(), "ParseLightingOptions returned options failing Check()");
}

}  // namespace ptisim::fuzz
