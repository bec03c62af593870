#pragma once
// Seeded randomness. One seed in a run's configuration drives everything:
// sequential draws use Rng; parallel code (per pixel, per tile) uses the
// counter-based HashUniform so the result does not depend on thread order.

#include <cstdint>
#include <random>

namespace ptisim::slam {

// 64-bit mixing function (SplitMix64 finaliser).
inline uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Hash of several counters, e.g. (seed, frame, pixel, sample).
inline uint64_t HashCombine(uint64_t a, uint64_t b) { return Mix64(a ^ Mix64(b)); }

// Uniform double in [0, 1) from a hash value.
inline double HashToUnit(uint64_t h) { return (h >> 11) * (1.0 / 9007199254740992.0); }

// Uniform in [0, 1) determined by (seed, a, b, c) alone.
inline double HashUniform(uint64_t seed, uint64_t a, uint64_t b = 0, uint64_t c = 0) {
  return HashToUnit(HashCombine(HashCombine(HashCombine(seed, a), b), c));
}

// Sequential generator; the same seed gives the same stream on every machine
// (mt19937_64 is specified by the standard; distributions are done by hand
// because std:: distributions are implementation-defined).
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1).
  double Uniform() { return HashToUnit(engine_()); }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Integer uniform in [lo, hi] (inclusive).
  int64_t UniformInt(int64_t lo, int64_t hi);
  // Standard normal scaled by sigma (Box-Muller, one value per call).
  double Normal(double mean = 0.0, double sigma = 1.0);
  // A derived seed for a sub-component, e.g. rng.Fork() for a texture.
  uint64_t Fork() { return Mix64(engine_()); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace ptisim::slam
