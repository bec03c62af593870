#pragma once
// Reading the fields of one CSV line (survey.csv, objects.csv): split at
// commas, numbers parsed whole and locale-independently.

#include <string>
#include <vector>

#include "slam/core/error.h"

namespace ptisim::slam {

// The comma-separated fields of `line` (a trailing comma gives an empty last field).
std::vector<std::string> SplitCsvFields(const std::string& line);

// A finite double filling the whole field (surrounding blanks allowed);
// InputError at `where` otherwise.
double ParseCsvNumber(const std::string& text, const InputLocation& where);

}  // namespace ptisim::slam
