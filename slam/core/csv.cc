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

namespace {

std::string TrimField(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  return first == std::string::npos
             ? std::string()
             : text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

}  // namespace

int64_t ParseCsvInteger(const std::string& text, const InputLocation& where, int64_t min,
                        int64_t max) {
  const std::string s = TrimField(text);
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || value < min ||
      value > max)
    throw InputError(where, "'" + s + "' is not an integer");
  return value;
}

double ParseCsvNumber(const std::string& text, const InputLocation& where) {
  const std::string s = TrimField(text);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size())
    throw InputError(where, "'" + s + "' is not a number");
  if (!std::isfinite(value)) throw InputError(where, "'" + s + "' is not finite");
  return value;
}

std::vector<CsvRow> ReadCsvRows(const std::string& text, const std::string& file_name,
                                const std::string& header) {
  const size_t columns = SplitCsvFields(header).size();
  std::istringstream in(text);
  std::vector<CsvRow> rows;
  bool have_header = false;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!have_header) {
      if (line != header)
        throw InputError(InputLocation{file_name, line_no, 0, ""},
                         "wrong header; expected '" + header + "'");
      have_header = true;
      continue;
    }
    CsvRow row{line_no, SplitCsvFields(line)};
    if (row.fields.size() != columns)
      throw InputError(InputLocation{file_name, line_no, 0, ""},
                       "expected " + std::to_string(columns) + " columns, got " +
                           std::to_string(row.fields.size()));
    rows.push_back(std::move(row));
  }
  if (!have_header)
    throw InputError(InputLocation{file_name, 0, 0, ""},
                     "empty file; expected the header '" + header + "'");
  return rows;
}

}  // namespace ptisim::slam
