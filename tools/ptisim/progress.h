#pragma once
// The one progress line of the long commands (render, run, bench, slam,
// vocab train): "LABEL: NOUN k/N  r NOUNs/s  ETA s", rewritten in place on
// stderr. Silent when stderr is no terminal, under CI (the CI variable set),
// or with --quiet: logs and job files get the summary only.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace ptisim::tools {

class Progress {
 public:
  Progress(std::string label, std::string noun, long total, bool quiet)
      : label_(std::move(label)),
        noun_(std::move(noun)),
        total_(total),
        enabled_(!quiet && isatty(STDERR_FILENO) && std::getenv("CI") == nullptr),
        start_(std::chrono::steady_clock::now()) {}

  bool enabled() const { return enabled_; }
  // `done` of the total so far.
  void Update(long done) const {
    if (!enabled_) return;
    const double rate = done / std::max(Seconds(), 1e-9);
    std::fprintf(stderr, "\r%s: %s %ld/%ld  %.1f %ss/s  ETA %.0f s   ", label_.c_str(),
                 noun_.c_str(), done, total_, rate, noun_.c_str(),
                 (total_ - done) / std::max(rate, 1e-9));
  }
  // Ends the line (once the work is done).
  void Finish() const {
    if (enabled_) std::fprintf(stderr, "\n");
  }
  // Since construction.
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string label_, noun_;
  long total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ptisim::tools
