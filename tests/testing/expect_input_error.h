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

// Runs `f`, expecting an InputError at exactly `file`, `line` and `field`
// (0 and "" when the error names none) whose message contains `words`.
template <typename F>
void ExpectInputErrorAt(F f, const std::string& file, int line, const std::string& field,
                        const std::string& words) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one at line " << line;
  } catch (const slam::InputError& e) {
    EXPECT_EQ(e.where().file, file);
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().field, field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace ptisim::testing
