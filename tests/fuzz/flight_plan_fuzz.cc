// Fuzzes the flight plan reader (sim::ParseFlightPlan, what `--plan` reads).
// The trajectory is not built: that needs a scene and is no parsing.

#include <string>
#include <string_view>

#include "sim/flight/flight_plan.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  sim::ParseFlightPlan(std::string(input), "fuzz/plan.yaml");
}

}  // namespace ptisim::fuzz
