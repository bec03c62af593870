#pragma once
// Timestamps are int64 nanoseconds everywhere; seconds only at the edges.

#include <chrono>
#include <cmath>
#include <cstdint>

namespace ptisim::slam {

using TimestampNs = int64_t;

constexpr TimestampNs kNsPerSecond = 1'000'000'000;

inline double NsToSeconds(TimestampNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }
inline TimestampNs SecondsToNs(double t_s) {
  return static_cast<TimestampNs>(std::llround(t_s * 1e9));
}

// A wall-clock stopwatch for module timings (not for timestamps).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  // Milliseconds since construction.
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ptisim::slam
