#pragma once
// Builds the triangles of a scene from its description: lattice tower,
// insulator strings with fittings, stands, conductors, roof or field,
// background buildings, and imported glTF models.

#include <cstdint>

#include "sim/scene/scene.h"
#include "sim/scene/scene_spec.h"

namespace ptisim::sim {

// Deterministic for (spec, seed): textures, clutter and buildings draw from
// `seed`. Components (ground truth centroids) are computed. Throws
// slam::InputError when an imported model cannot be read.
Scene BuildScene(const SceneSpec& spec, uint64_t seed);

}  // namespace ptisim::sim
