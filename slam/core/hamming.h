#pragma once
// Hamming distance of 256-bit binary descriptors (ORB's): the one
// implementation behind matching, map-point descriptors and the vocabulary.

#include <cstdint>
#include <cstring>

namespace ptisim::slam {

// Set bits of x. Bit arithmetic instead of __builtin_popcountll, which is a
// library call on the generic x86-64 target we build for (no POPCNT).
inline int PopCount64(uint64_t x) {
  x = x - ((x >> 1) & 0x5555555555555555ULL);
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((x * 0x0101010101010101ULL) >> 56);
}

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
