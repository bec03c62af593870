#pragma once
// Smooth seeded noise for the simulated segmenter: value noise on the integer
// lattice of (x, y, t), remapped to be about uniform on [0, 1) so that
// `SmoothNoise(...) < p` selects a fraction p of the samples. Counter-based
// (slam/core/random.h): a value depends only on its arguments.

#include <cstdint>

namespace ptisim::sim {

// Raw value noise in [0, 1], C2-smooth (quintic fade), lattice spacing 1.
double ValueNoise(uint64_t seed, double x, double y, double t);

// ValueNoise passed through its own CDF: about uniform on [0, 1), same
// smoothness. Spatial features are about one lattice unit across.
double SmoothNoise(uint64_t seed, double x, double y, double t);

}  // namespace ptisim::sim
