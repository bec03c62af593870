#pragma once
// Synthetic binary descriptors for the loop-closure tests: random 256-bit
// rows, and noisy copies with an exact number of flipped bits, from which
// clustered training sets with a known grouping are built.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "slam/core/random.h"
#include "slam/bow/vocabulary.h"

namespace ptisim::slam::testing {

// `n` uniformly random 32-byte descriptors (CV_8U, one per row).
inline cv::Mat RandomDescriptors(int n, Rng* rng) {
  cv::Mat d(n, kDescriptorBytes, CV_8U);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < kDescriptorBytes; ++c) {
      d.at<uint8_t>(r, c) = static_cast<uint8_t>(rng->UniformInt(0, 255));
    }
  }
  return d;
}

// `row` with exactly `flips` distinct bits inverted, chosen at random.
inline cv::Mat FlipBits(const cv::Mat& row, int flips, Rng* rng) {
  cv::Mat out = row.clone();
  std::vector<bool> flipped(8 * kDescriptorBytes, false);
  for (int f = 0; f < flips;) {
    const int bit = static_cast<int>(rng->UniformInt(0, 8 * kDescriptorBytes - 1));
    if (flipped[static_cast<size_t>(bit)]) continue;
    flipped[static_cast<size_t>(bit)] = true;
    out.at<uint8_t>(0, bit / 8) ^= static_cast<uint8_t>(1u << (bit % 8));
    ++f;
  }
  return out;
}

// Every row of `rows` with `flips` bits inverted.
inline cv::Mat NoisyCopy(const cv::Mat& rows, int flips, Rng* rng) {
  cv::Mat out(rows.rows, rows.cols, CV_8U);
  for (int r = 0; r < rows.rows; ++r)
    FlipBits(rows.row(r), flips, rng).copyTo(out.row(r));
  return out;
}

// `members` noisy copies (`flips` bits each) of row `centre` of `centres`.
inline cv::Mat ClusterMembers(const cv::Mat& centres, int centre, int members, int flips,
                              Rng* rng) {
  cv::Mat out;
  for (int m = 0; m < members; ++m)
    out.push_back(FlipBits(centres.row(centre), flips, rng));
  return out;
}

// The descriptor in row `r` of `rows`.
inline BinaryDescriptor Row(const cv::Mat& rows, int r) {
  return ToBinaryDescriptor(rows.ptr<uint8_t>(r));
}

}  // namespace ptisim::slam::testing
