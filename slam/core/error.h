#pragma once
// Bad user input (a file, a field, an option): throw InputError naming where.
// The ptisim tool catches it, prints the message and exits with code 2.

#include <stdexcept>
#include <string>
#include <vector>

namespace ptisim::slam {

// Where in the user's input a problem is. Line and column are 1-based; 0
// means unknown.
struct InputLocation {
  std::string file;   // path as the user gave it
  int line = 0;       // 1-based line, 0 if unknown
  int column = 0;     // 1-based column, 0 if unknown
  std::string field;  // dotted field path, e.g. "tower.crossarm.span_m"
};

class InputError : public std::runtime_error {
 public:
  InputError(const InputLocation& where, const std::string& what);
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  const InputLocation& where() const { return where_; }

 private:
  InputLocation where_;
};

// "a, b, c": the choices an error or a help text lists.
std::string JoinChoices(const std::vector<std::string>& choices);

}  // namespace ptisim::slam
