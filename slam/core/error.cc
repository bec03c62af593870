#include "slam/core/error.h"

namespace ptisim::slam {
namespace {

std::string Format(const InputLocation& where, const std::string& what) {
  std::string s = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    s += ":" + std::to_string(where.line);
    if (where.column > 0) s += ":" + std::to_string(where.column);
  }
  s += ": ";
  if (!where.field.empty()) s += "field '" + where.field + "': ";
  return s + what;
}

}  // namespace

InputError::InputError(const InputLocation& where, const std::string& what)
    : std::runtime_error(Format(where, what)), where_(where) {}

std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string s;
  for (size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
  return s;
}

}  // namespace ptisim::slam
