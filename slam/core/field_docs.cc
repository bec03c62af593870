#include "slam/core/field_docs.h"

#include <algorithm>
#include <sstream>
#include <utility>
#include <vector>

#include "slam/core/check.h"

namespace ptisim::slam {
namespace {

bool EndsWith(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// A cell's text with the characters markdown tables reserve escaped.
std::string Cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// "a.b.c" -> ("a.b", "c"); a top-level field has the parent "".
std::pair<std::string, std::string> SplitPath(const std::string& path) {
  const size_t dot = path.rfind('.');
  if (dot == std::string::npos) return {"", path};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

int Depth(const std::string& path) {
  int depth = 0;
  for (const char c : path) depth += c == '.';
  return depth;
}

// `words` broken into lines of at most `width` characters (a longer word
// stands alone on its line).
std::vector<std::string> Wrap(const std::string& words, size_t width) {
  std::vector<std::string> lines{""};
  std::istringstream in(words);
  for (std::string word; in >> word;) {
    if (!lines.back().empty() && lines.back().size() + 1 + word.size() > width)
      lines.push_back("");
    lines.back() += (lines.back().empty() ? "" : " ") + word;
  }
  return lines;
}

}  // namespace

std::string UnitOfField(const std::string& path) {
  static const std::vector<std::pair<std::string, std::string>> kSuffixes = {
      {"_mps", "m/s"}, {"_dps", "deg/s"},  {"_hz", "Hz"},  {"_deg", "deg"},
      {"_px", "px"},   {"_kpx", "1/kpx"}, {"_ms", "ms"},   {"_m", "m"},
      {"_s", "s"},     {"_h", "h"},        {"_frames", "frames"}};
  const std::string name = SplitPath(path).second;
  for (const auto& [suffix, unit] : kSuffixes) {
    if (EndsWith(name, suffix)) return unit;
  }
  return "";
}

std::vector<std::string> EdgeValues(const FieldRecord& f) {
  if (f.type == "bool") return {"true", "false"};
  std::vector<std::string> values;
  if (f.type == "choice") {
    std::istringstream in(f.range);
    for (std::string word; in >> word;) {
      if (word != "|") values.push_back(word);
    }
    return values;
  }
  if (f.type != "integer" && f.type != "number") return values;
  const size_t comma = f.range.find(", ");
  if (f.range.size() < 5 || f.range.front() != '[' || comma == std::string::npos)
    return values;
  values.push_back(f.range.substr(1, comma - 1));
  values.push_back(f.range.substr(comma + 2, f.range.size() - comma - 3));
  if (f.type == "integer") values.push_back(std::to_string(std::stoi(values[0]) + 1));
  return values;
}

std::string FieldTable(const FieldLog& log, const std::string& prefix) {
  std::string table =
      "| field | type | unit | default | range | meaning |\n"
      "|---|---|---|---|---|---|\n";
  for (const FieldRecord& r : log) {
    // A default in words ("0.2 x span_m") reads as text, a value as code.
    std::string value = r.default_value;
    if (r.required) {
      value = "*required*";
    } else if (!value.empty()) {
      value = r.default_in_words ? "*" + value + "*" : "`" + value + "`";
    }
    table += "| `" + prefix + r.path + "` | " + Cell(r.type) + " | " +
             UnitOfField(r.path) + " | " + value + " | " + Cell(r.range) + " | " +
             Cell(r.meaning) + " |\n";
  }
  return table;
}

std::string CommentedDefaults(const FieldLog& log, const std::string& header,
                              int width) {
  std::string out;
  for (const std::string& line : Wrap(header, static_cast<size_t>(width) - 2))
    out += "# " + line + "\n";
  // Comments start in one column, past the longest `key: value` but for a
  // few long ones.
  constexpr size_t kCommentColumn = 26;
  for (const FieldRecord& r : log) {
    PTISIM_CHECK(!r.required) << r.path << " has no default to write";
    const std::string indent(2 * static_cast<size_t>(Depth(r.path)), ' ');
    // A default in words has no value to write: the field is left out, as a
    // comment naming it.
    std::string code =
        indent + (r.default_in_words ? "# " : "") + SplitPath(r.path).second + ":";
    if (r.type != "mapping" && !r.default_in_words) code += " " + r.default_value;
    const std::string meaning = r.default_in_words
                                    ? r.meaning + " (default: " + r.default_value + ")"
                                    : r.meaning;
    if (meaning.empty()) {
      out += code + "\n";
      continue;
    }
    const size_t column = std::max(kCommentColumn, code.size() + 2);
    const size_t room = static_cast<size_t>(width) > column + 12
                            ? static_cast<size_t>(width) - column - 2
                            : 40;
    const std::vector<std::string> lines = Wrap(meaning, room);
    for (size_t i = 0; i < lines.size(); ++i) {
      const std::string lead = i == 0 ? code : std::string();
      out += lead + std::string(column - lead.size(), ' ') + "# " + lines[i] + "\n";
    }
  }
  return out;
}

}  // namespace ptisim::slam
