#pragma once
// Hamming distance of 256-bit binary descriptors (ORB's): the one
// implementation behind matching, map-point descriptors and the vocabulary.

#include <cstdint>
#include <cstring>

namespace ptisim::slam {

// Set bits of x: one POPCNT instruction on the x86-64-v2 baseline we build
// for (CMakeLists.txt), a libgcc call on generic x86-64.
inline int PopCount64(uint64_t x) { return __builtin_popcountll(x); }

// Bits that differ between two 32-byte descriptors.
inline int HammingDistance256(const uint8_t* a, const uint8_t* b) {
  int distance = 0;
  for (int i = 0; i < 32; i += 8) {
    uint64_t x = 0, y = 0;
    std::memcpy(&x, a + i, sizeof(x));
    std::memcpy(&y, b + i, sizeof(y));
    distance += PopCount64(x ^ y);
  }
  return distance;
}

}  // namespace ptisim::slam
