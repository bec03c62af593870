#pragma once
// SLAM settings from YAML (scenes/slam/pti_slam.yaml documents every field;
// the defaults are the paper's, Section 4.1). Overrides use the "slam." prefix:
// `--set slam.orb.features=2000`.

#include <string>
#include <vector>

#include "slam/core/yaml_reader.h"
#include "slam/pipeline/system.h"

namespace ptisim::slam {

// Reads `path` ("" for the built-in defaults) with `overrides`; unknown fields
// and out-of-range values throw InputError naming file, line and field.
SystemOptions LoadSystemOptions(const std::string& path,
                                const std::vector<YamlOverride>& overrides);

}  // namespace ptisim::slam
