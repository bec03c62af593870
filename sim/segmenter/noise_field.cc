#include "sim/segmenter/noise_field.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

double Fade(double f) { return f * f * f * (f * (f * 6.0 - 15.0) + 10.0); }

// One SplitMix64 finaliser per lattice point (the hot path of the
// segmenter): distinct odd multipliers keep nearby points apart.
double Lattice(uint64_t seed, int64_t x, int64_t y, int64_t t) {
  return slam::HashToUnit(slam::Mix64(seed +
                                      static_cast<uint64_t>(x) * 0x9e3779b97f4a7c15ULL +
                                      static_cast<uint64_t>(y) * 0xc2b2ae3d27d4eb4fULL +
                                      static_cast<uint64_t>(t) * 0x165667b19e3779f9ULL));
}

double Lerp(double a, double b, double w) { return a + (b - a) * w; }

constexpr int kBins = 4096;

// CDF of ValueNoise at random positions, tabulated on a uniform grid of
// values: trilinear interpolation of uniforms concentrates values near 0.5,
// and the segmenter's parameters are fractions of pixels, so values go
// through this CDF (an O(1) lookup).
const std::array<float, kBins + 1>& CdfTable() {
  static const std::array<float, kBins + 1> table = [] {
    constexpr int kSamples = 1 << 18;
    std::vector<int> histogram(kBins, 0);
    for (int i = 0; i < kSamples; ++i) {
      const double x = 1000.0 * slam::HashUniform(0x5e6, i, 0);
      const double y = 1000.0 * slam::HashUniform(0x5e6, i, 1);
      const double t = 1000.0 * slam::HashUniform(0x5e6, i, 2);
      const double v = ValueNoise(0x9a7, x, y, t);
      ++histogram[std::min(kBins - 1, static_cast<int>(v * kBins))];
    }
    std::array<float, kBins + 1> cdf{};
    int below = 0;
    for (int k = 0; k < kBins; ++k) {
      cdf[k] = static_cast<float>(below) / kSamples;
      below += histogram[k];
    }
    cdf[kBins] = 1.0f;
    return cdf;
  }();
  return table;
}

}  // namespace

double ValueNoise(uint64_t seed, double x, double y, double t) {
  const double fx = std::floor(x), fy = std::floor(y), ft = std::floor(t);
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy),
             it = static_cast<int64_t>(ft);
  const double wx = Fade(x - fx), wy = Fade(y - fy), wt = Fade(t - ft);
  double plane[2];
  for (int dt = 0; dt < 2; ++dt) {
    const double a =
        Lerp(Lattice(seed, ix, iy, it + dt), Lattice(seed, ix + 1, iy, it + dt), wx);
    const double b = Lerp(Lattice(seed, ix, iy + 1, it + dt),
                          Lattice(seed, ix + 1, iy + 1, it + dt), wx);
    plane[dt] = Lerp(a, b, wy);
  }
  return Lerp(plane[0], plane[1], wt);
}

double SmoothNoise(uint64_t seed, double x, double y, double t) {
  const std::array<float, kBins + 1>& cdf = CdfTable();
  const double v = ValueNoise(seed, x, y, t) * kBins;
  const int k = std::clamp(static_cast<int>(v), 0, kBins - 1);
  const double u = cdf[k] + (cdf[k + 1] - cdf[k]) * (v - k);
  return std::min(u, std::nextafter(1.0, 0.0));
}

}  // namespace ptisim::sim
