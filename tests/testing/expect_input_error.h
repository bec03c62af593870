#pragma once
// Asserting that bad input is refused the way users are promised: with a
// slam::InputError whose message names the file, line and field.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/error.h"

namespace ptisim::testing {

// Runs `f`, expecting an InputError whose message contains every `parts`.
template <typename F>
void ExpectInputError(F f, const std::vector<std::string>& parts) {
  try {
    f();
    FAIL() << "no InputError thrown";
  } catch (const slam::InputError& e) {
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
}

}  // namespace ptisim::testing
