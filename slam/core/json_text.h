#pragma once
// JSON as ptisim writes it (reports, manifests, summaries). Paths and
// messages come from the user and need not be valid UTF-8 (a Linux file name
// is any bytes); nlohmann's dump() throws on those, after a whole run, so
// every document is written with invalid bytes replaced by U+FFFD instead.

#include <string>

#include <nlohmann/json.hpp>

namespace ptisim::slam {

// `j` as text indented by `indent` spaces (-1: one line), with a final
// newline when indented.
inline std::string JsonText(const nlohmann::json& j, int indent = 2) {
  const std::string text =
      j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  return indent >= 0 ? text + "\n" : text;
}

}  // namespace ptisim::slam
