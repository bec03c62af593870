#pragma once
// SLAM settings from YAML. The reader declares every field once, with its
// default (the paper's, Section 4.1), range and meaning; scenes/slam/pti_slam.yaml
// and docs/configuration.md are generated from it (ptisim docs). Overrides use the
// "slam." prefix:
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
SystemOptions ReadSystemOptions(const YamlMap& root);
// Every field ReadSystemOptions reads, with its default, range and meaning.
FieldLog DescribeSystemOptions();

}  // namespace ptisim::slam
