#pragma once
// Reference pages generated from the fields a reader declares (FieldLog,
// slam/core/yaml_reader.h): a markdown table per file kind for
// docs/configuration.md, and a commented YAML file of the defaults
// (scenes/slam/pti_slam.yaml). Tests compare the committed pages with these.

#include <string>
#include <vector>

#include "slam/core/yaml_reader.h"

namespace ptisim::slam {

// The unit a field's name ends in ("radius_m": "m", "yaw_rate_dps": "deg/s"),
// or "" for a name without one.
std::string UnitOfField(const std::string& path);

// The values a field's declared range allows at its edges, as --set would
// give them: both bounds and, for whole numbers, the one above the lowest
// (where a parity rule shows); every choice; true and false. Empty for other
// types and one-sided ranges. Tests read every field at these.
std::vector<std::string> EdgeValues(const FieldRecord& field);

// A markdown table of the fields: name (with `prefix`, as --set takes it),
// type, unit, default, range, meaning. Mappings are rows too.
std::string FieldTable(const FieldLog& log, const std::string& prefix);

// The fields as a YAML document of their defaults, each commented with its
// meaning (wrapped under `width` columns). Every field must have a default;
// one given in words is written as a comment.
std::string CommentedDefaults(const FieldLog& log, const std::string& header,
                              int width = 90);

}  // namespace ptisim::slam
