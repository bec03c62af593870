// Fuzzes the vocabulary file reader (slam::Vocabulary::Load, what
// `--vocabulary` reads), then uses what it loaded.
//
// The file ends in a checksum of every byte before it, checked last. The
// harness rewrites those 8 bytes to match, or almost no mutated input would
// ever load and the use of a loaded tree (renumbering a version 1 tree,
// descending it) would go unfuzzed; a mismatch is one comparison, which
// tests/slam/bow/vocabulary_test.cc covers.

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "slam/bow/bow_vector.h"
#include "slam/bow/vocabulary.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  constexpr size_t kChecksumBytes = 8;
  std::string file(input);
  if (file.size() >= kChecksumBytes) {
    const size_t body = file.size() - kChecksumBytes;
    const uint64_t h = Fnv1a64(std::string_view(file).substr(0, body));
    for (size_t i = 0; i < kChecksumBytes; ++i)
      file[body + i] = static_cast<char>((h >> (8 * i)) & 0xff);
  }
  const slam::Vocabulary vocabulary =
      slam::Vocabulary::Load(ScratchFile("vocabulary.bin", file));
  // A loaded vocabulary must serve every descriptor: four made of the input's
  // bytes, descended at every level.
  cv::Mat descriptors(4, slam::kDescriptorBytes, CV_8U);
  for (int i = 0; i < descriptors.rows * descriptors.cols; ++i)
    descriptors.data[i] =
        static_cast<uint8_t>(file[static_cast<size_t>(i) % file.size()]);
  for (int levels_up = 0; levels_up <= vocabulary.depth(); ++levels_up) {
    slam::BowVector bow;
    slam::FeatureVector features;
    vocabulary.Transform(descriptors, &bow, &features, levels_up);
  }
  for (int word = 0; word < std::min(vocabulary.WordCount(), 16); ++word)
    vocabulary.WordWeight(static_cast<slam::WordId>(word));
}

}  // namespace ptisim::fuzz
