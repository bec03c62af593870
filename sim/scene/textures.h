#pragma once
// Procedural, seeded, tileable material textures. They are built to give a
// feature-based (ORB) SLAM strong, well-spread corners at several scales:
// every generator draws structure from about 4 to 100 texels with real
// contrast, so detail survives the renderer's trilinear mip filtering. All
// textures wrap seamlessly (uv repeat) and depend on the seed alone.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace ptisim::sim {

// Every size argument is the texture's width and height in texels; it must be
// a power of two of at least 64 (a programmer error otherwise). Each result
// has `srgb` filled, `mips` built and `name` set to the texture's kind
// ("gravel", ...).

// Roof gravel / ballast: dense faceted and rounded stones, about 4 to 22 texels
// across, varied shade and hue, dark gaps and contact shadows.
Texture MakeGravelTexture(uint64_t seed, int size = 1024);
// Grey or bitumen roof membrane: lapped sheet seams, patches, stains, drains,
// walkway pads, painted markings and debris.
Texture MakeRoofMembraneTexture(uint64_t seed, int size = 1024);
// Formed concrete (slab, parapet): aggregate speckle, bug holes, formwork
// panel joints with tie holes, rust and water stains, cracks.
Texture MakeConcreteTexture(uint64_t seed, int size = 512);
// Stretcher-bond brickwork: per-brick colour, mortar joints, chips, soot and
// efflorescence.
Texture MakeBrickTexture(uint64_t seed, int size = 512);
// A distant building facade: floors and a window grid (framed dark glass with
// reflections, lit and curtained panes), signage blocks, AC units, dirt
// streaks. Wall colour, floor count and window layout vary with the seed.
Texture MakeFacadeTexture(uint64_t seed, int size = 1024);
// Field ground: grass clumps and blades, dirt patches, vehicle tracks, stones.
Texture MakeGrassTexture(uint64_t seed, int size = 1024);
// Near-white multiplier for galvanised tower steel: zinc spangle, patina,
// rust spots and dark bolt-like marks.
Texture MakeGalvanisedSteelTexture(uint64_t seed, int size = 256);
// Near-white multiplier for glazed ceramic insulator discs: faint mottling.
Texture MakeGlazeTexture(uint64_t seed, int size = 256);

// Builds the texture of the given kind (one of TextureNames()) at its default
// size; throws std::invalid_argument naming the valid kinds otherwise.
Texture MakeTextureByName(const std::string& name, uint64_t seed);
// The kinds MakeTextureByName accepts: "gravel", "roof_membrane", "concrete",
// "brick", "facade", "grass", "galvanised_steel", "glaze".
const std::vector<std::string>& TextureNames();

}  // namespace ptisim::sim
