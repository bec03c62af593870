// SmoothNoise is about uniform (so options are fractions of pixels), smooth,
// and seeded.

#include <cmath>

#include <gtest/gtest.h>

#include "sim/segmenter/noise_field.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

TEST(NoiseField, IsAboutUniform) {
  int below[4] = {};
  constexpr int kSamples = 40000;
  for (int i = 0; i < kSamples; ++i) {
    const double v = SmoothNoise(77, 0.37 * i, 0.11 * i + 5, 0.013 * i);
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    for (int q = 0; q < 4; ++q) below[q] += v < 0.1 + 0.25 * q;
  }
  for (int q = 0; q < 4; ++q) {
    EXPECT_NEAR(below[q] / static_cast<double>(kSamples), 0.1 + 0.25 * q, 0.02) << q;
  }
}

TEST(NoiseField, IsSmoothAndSeeded) {
  double max_step = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double x = 0.01 * i;
    max_step = std::max(max_step, std::abs(ValueNoise(3, x + 0.01, 1.5, 2.5) -
                                           ValueNoise(3, x, 1.5, 2.5)));
  }
  EXPECT_LT(max_step, 0.05);
  EXPECT_EQ(SmoothNoise(3, 1.3, 2.7, 0.4), SmoothNoise(3, 1.3, 2.7, 0.4));
  EXPECT_NE(SmoothNoise(3, 1.3, 2.7, 0.4), SmoothNoise(4, 1.3, 2.7, 0.4));
}

}  // namespace
}  // namespace ptisim::sim
