#pragma once
// Programmer-error checks: a failed PTISIM_CHECK is a bug, never bad input.
// It prints the condition and location and aborts. Bad user input throws
// InputError (slam/core/error.h) instead.

#include <cstdlib>
#include <iostream>
#include <sstream>

namespace ptisim::slam::internal {

class CheckFailure {
 public:
  CheckFailure(const char* condition, const char* file, int line) {
    stream_ << file << ":" << line << ": check failed: " << condition << " ";
  }
  [[noreturn]] ~CheckFailure() {
    std::cerr << stream_.str() << std::endl;
    std::abort();
  }
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

// Swallows the stream expression when the check passes.
struct Voidify {
  void operator&(std::ostream&) {}
};

}  // namespace ptisim::slam::internal

#define PTISIM_CHECK(condition)                                                    \
  (condition)                                                                      \
      ? (void)0                                                                    \
      : ::ptisim::slam::internal::Voidify() &                                      \
            ::ptisim::slam::internal::CheckFailure(#condition, __FILE__, __LINE__) \
                .stream()
