// Fuzzes the GNSS fixes reader (slam::ParseGnssCsv: the gnss.csv of a
// sequence, which `ptisim slam` hands to the SLAM).

#include <string>
#include <string_view>
#include <vector>

#include "slam/core/gnss.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  const std::vector<slam::GnssFix> fixes =
      slam::ParseGnssCsv(std::string(input), "gnss.csv");
  // What ParseGnssCsv promises of the fixes it returns (slam/core/gnss.h).
  for (size_t k = 1; k < fixes.size(); ++k)
    CheckPromise(fixes[k].t_ns > fixes[k - 1].t_ns,
                 "ParseGnssCsv returned unordered times");
  for (const slam::GnssFix& f : fixes)
    CheckPromise(f.accuracy_horizontal_m >= 0.0 && f.accuracy_vertical_m >= 0.0,
                 "ParseGnssCsv returned a negative accuracy");
}

}  // namespace ptisim::fuzz
