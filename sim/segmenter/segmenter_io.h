#pragma once
// YAML reading of SimulatedSegmenter::Options. A segmenter section names a
// base profile and overrides any field by its Options name, e.g.
//   profile: segnet-paper        # perfect | segnet-paper | noisy | poor
//   edge_bias_px: -1.2
//   false_blobs_per_kpx: {fitting: 2.0, tower: 0.1}
// Unknown fields and out-of-range values throw slam::InputError naming the
// file, line and field.

#include <string>
#include <vector>

#include "sim/segmenter/segmenter.h"
#include "slam/core/yaml_reader.h"

namespace ptisim::sim {

// Options from a mapping (profile default: segnet-paper); calls map.Finish().
SimulatedSegmenter::Options ReadSegmenterOptions(const slam::YamlMap& map);

// Options from a YAML file whose root is such a mapping; `overrides` apply
// with the prefix "segmenter." (e.g. --set segmenter.edge_noise_px=2).
SimulatedSegmenter::Options LoadSegmenterOptions(
    const std::string& path, const std::vector<slam::YamlOverride>& overrides = {});

// Every field the reader reads, as it declares them, for the generated
// reference (slam/core/field_docs.h); defaults are segnet-paper's.
slam::FieldLog DescribeSegmenterOptions();

}  // namespace ptisim::sim
