#include "slam/core/csv.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace ptisim::slam {

std::vector<std::string> SplitCsvFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

double ParseCsvNumber(const std::string& text, const InputLocation& where) {
  const size_t first = text.find_first_not_of(" \t\r");
  const std::string s =
      first == std::string::npos
          ? std::string()
          : text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw InputError(where, "'" + s + "' is not a number");
  if (!std::isfinite(value)) throw InputError(where, "'" + s + "' is not finite");
  return value;
}

}  // namespace ptisim::slam
