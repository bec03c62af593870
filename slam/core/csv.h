#pragma once
// Reading CSV files with an exact header (survey.csv, gnss.csv) and the
// fields of one line (also objects.csv): split at commas, numbers parsed
// whole and locale-independently.

#include <cstdint>
#include <string>
#include <vector>

#include "slam/core/error.h"

namespace ptisim::slam {

// The comma-separated fields of `line` (a trailing comma gives an empty last field).
std::vector<std::string> SplitCsvFields(const std::string& line);

// A finite double filling the whole field (surrounding blanks allowed);
// InputError at `where` otherwise.
double ParseCsvNumber(const std::string& text, const InputLocation& where);

// An integer filling the whole field (surrounding blanks allowed), in
// [min, max]; InputError at `where` ("'...' is not an integer") otherwise.
int64_t ParseCsvInteger(const std::string& text, const InputLocation& where,
                        int64_t min = INT64_MIN, int64_t max = INT64_MAX);

// One data row of a CSV text: its fields and its 1-based line.
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

// The data rows of `text`, whose first non-blank line must be `header`
// exactly; every row must have as many fields as the header. Blank lines are
// skipped, CRLF line ends accepted. Throws InputError naming `file_name` (and
// the line) for an empty text, a wrong header or a row of another width.
std::vector<CsvRow> ReadCsvRows(const std::string& text, const std::string& file_name,
                                const std::string& header);

}  // namespace ptisim::slam
