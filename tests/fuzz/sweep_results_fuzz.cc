// Fuzzes the reading of sweep and run folders as `ptisim sweep merge` does
// (tools::ReadResults), and the merge of what was read, which reads the
// reports' fields: the tables and JSON it writes (SummarizeCells,
// FormatSummary, ResultsCsv, SummaryJson) and the report with its charts
// (WriteSweepReport), all into the scratch folder. One input is the folder's
// files: kSweepFiles, separated by kFileSeparator (tests/fuzz/fuzz_util.h).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "slam/core/json_text.h"
#include "tests/fuzz/fuzz_util.h"
#include "tools/ptisim/run_report.h"
#include "tools/ptisim/sweep.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  const std::string dir = ScratchDir() + "/sweep";
  WriteFileSet(dir, kSweepFiles, input);
  const tools::MergeInput merged = tools::ReadResults({dir});
  const std::vector<tools::CellSummary> cells = tools::SummarizeCells(merged.results);
  const std::string summary = tools::FormatSummary(merged, cells);
  tools::ResultsCsv(merged.results);
  // As the merge writes summary.json.
  slam::JsonText(tools::SummaryJson(merged, cells));
  const std::string out = ScratchDir() + "/merged";
  std::filesystem::create_directories(out);
  tools::WriteSweepReport(out, merged, cells, summary);
}

}  // namespace ptisim::fuzz
