#include "slam/core/yaml_reader.h"

#include "slam/core/text_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

namespace ptisim::slam {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The shortest text that reads back as `v` exactly: a default as the
// generated reference writes it.
std::string ExactNumber(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15)
    return std::to_string(static_cast<long long>(v));
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

std::string RangeText(double min, double max) {
  const bool low = min > -1e299, high = max < 1e299;
  if (!low && !high) return "";
  if (!high) return ">= " + ExactNumber(min);
  if (!low) return "<= " + ExactNumber(max);
  return "[" + ExactNumber(min) + ", " + ExactNumber(max) + "]";
}

// "a.b[3].c" as "a.b[].c": a list's items share their fields' record.
std::string ItemlessPath(const std::string& path) {
  std::string out;
  bool in_index = false;
  for (const char c : path) {
    if (c == '[') in_index = true;
    if (c == ']') in_index = false;
    if (!in_index || c == '[') out += c;
  }
  return out;
}

// Sets document[key] = value, creating maps along a dotted path.
void ApplyOverride(YAML::Node root, const YamlOverride& o, const std::string& source) {
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw InputError(InputLocation{"--set", 0, 0, o.key},
                     "cannot parse value '" + o.value + "': " + e.msg);
  }
  // yaml-cpp nodes are handles: walk with fresh handles, never reassign one.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsMap()) {
      throw InputError(InputLocation{"--set", 0, 0, o.key},
                       "'" + parts[i] + "' in " + source + " is not a mapping");
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

YAML::Node ParseDocument(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(InputLocation{name, e.mark.line + 1, e.mark.column + 1, ""},
                     "YAML syntax error: " + e.msg);
  }
}

// Throws for the first mapping whose key is not a plain name (`[a]: 1`), or
// that holds a key twice (yaml-cpp keeps both and answers lookups with the
// first, so the second would be ignored).
void CheckKeys(const YAML::Node& root, const std::string& name) {
  std::vector<YAML::Node> pending{root};  // iterative: documents may nest deeply
  while (!pending.empty()) {
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) pending.push_back(item);
      continue;
    }
    if (!node.IsMap()) continue;
    std::map<std::string, int> lines;
    for (const auto& kv : node) {
      pending.push_back(kv.second);
      const int line = kv.first.Mark().line + 1;
      if (!kv.first.IsScalar()) {
        throw InputError(InputLocation{name, line, kv.first.Mark().column + 1, ""},
                         "a field name must be plain text, not a list or a mapping");
      }
      const std::string key = kv.first.Scalar();
      const auto [it, fresh] = lines.emplace(key, line);
      if (!fresh) {
        throw InputError(InputLocation{name, line, kv.first.Mark().column + 1, key},
                         "field given twice (first on line " +
                             std::to_string(it->second) + "); keep one");
      }
    }
  }
}

}  // namespace

std::string NumbersText(const std::vector<double>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i)
    text += (i == 0 ? "" : ", ") + ExactNumber(values[i]);
  return text + "]";
}

void CheckOverridePrefixes(const std::vector<YamlOverride>& overrides,
                           const std::vector<std::string>& prefixes) {
  for (const YamlOverride& o : overrides) {
    bool read = false;
    for (const std::string& p : prefixes) {
      read = read || (o.key.size() > p.size() && o.key.compare(0, p.size(), p) == 0);
    }
    if (!read) {
      throw InputError(InputLocation{"--set", 0, 0, o.key},
                       "no input of this command has the field '" + o.key +
                           "'; its keys start with " + JoinChoices(prefixes) +
                           " (e.g. --set " + prefixes.front() + "FIELD=VALUE)");
    }
  }
}

FieldLog MergeFieldLogs(const std::vector<FieldLog>& logs) {
  FieldLog merged;
  for (const FieldLog& log : logs) {
    size_t next = 0;  // where a record new to `merged` goes
    for (const FieldRecord& r : log) {
      const auto same =
          std::find_if(merged.begin(), merged.end(),
                       [&](const FieldRecord& m) { return m.path == r.path; });
      if (same != merged.end()) {
        next = static_cast<size_t>(same - merged.begin()) + 1;
      } else {
        merged.insert(merged.begin() + static_cast<std::ptrdiff_t>(next), r);
        ++next;
      }
    }
  }
  return merged;
}

YamlOverride ParseOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError(InputLocation{"--set", 0, 0, text},
                     "expected key=value, e.g. --set plan.radius_m=3.5");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

YamlMap::YamlMap(YAML::Node node, std::shared_ptr<const std::string> file,
                 std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      read_keys_(std::make_shared<std::set<std::string>>()) {}

YamlMap YamlMap::Load(const std::string& path, const std::vector<YamlOverride>& overrides,
                      const std::string& override_prefix) {
  YAML::Node root = ParseDocument(ReadTextFile(path), path);
  if (root.IsNull()) {
    throw InputError(InputLocation{path, 0, 0, ""},
                     "the file has no fields (empty, or only comments); give a file "
                     "with settings, or leave the option out for the defaults");
  }
  return FromRoot(root, path, overrides, override_prefix);
}

YamlMap YamlMap::Parse(const std::string& text, const std::string& name,
                       const std::vector<YamlOverride>& overrides,
                       const std::string& override_prefix) {
  YAML::Node root = ParseDocument(text, name);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  return FromRoot(root, name, overrides, override_prefix);
}

YamlMap YamlMap::Describe(const std::string& text, const std::string& name,
                          std::shared_ptr<FieldLog> log) {
  YamlMap root = Parse(text, name);
  root.log_ = std::move(log);
  return root;
}

void YamlMap::Record(const std::string& key, const std::string& type,
                     const std::string& default_value, bool required,
                     const std::string& range, const FieldDoc& doc) const {
  if (!log_) return;
  const std::string path = ItemlessPath(FieldPath(key));
  for (const FieldRecord& r : *log_) {
    if (r.path == path) return;
  }
  log_->push_back({path, type, doc.default_is ? doc.default_is : default_value, required,
                   range, doc.meaning, doc.default_is != nullptr});
}

YamlMap YamlMap::FromRoot(YAML::Node root, const std::string& name,
                          const std::vector<YamlOverride>& overrides,
                          const std::string& override_prefix) {
  if (!root.IsMap()) {
    throw InputError(InputLocation{name, root.Mark().line + 1, 0, ""},
                     "expected a mapping of fields at the top level");
  }
  CheckKeys(root, name);
  for (const YamlOverride& o : overrides) {
    if (o.key.rfind(override_prefix, 0) != 0) continue;
    ApplyOverride(root, {o.key.substr(override_prefix.size()), o.value}, name);
  }
  return YamlMap(root, std::make_shared<const std::string>(name), "");
}

std::string YamlMap::FieldPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

InputLocation YamlMap::Where(const std::string& key) const {
  // Never assign one YAML::Node handle to another: that overwrites content.
  const bool has_key = !key.empty() && node_.IsMap() && node_[key].IsDefined();
  const YAML::Mark mark = has_key ? node_[key].Mark() : node_.Mark();
  const int line = mark.line >= 0 ? mark.line + 1 : 0;  // overrides have no mark
  return InputLocation{*file_, line, 0, key.empty() ? path_ : FieldPath(key)};
}

void YamlMap::Fail(const std::string& key, const std::string& message) const {
  throw InputError(Where(key), message);
}

bool YamlMap::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlMap::Get(const std::string& key) const {
  read_keys_->insert(key);
  if (!Has(key)) Fail(key, "required field is missing");
  return node_[key];
}

double YamlMap::ReadNumber(const std::string& key, double min, double max) const {
  const YAML::Node n = Get(key);
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    Fail(key, "expected a number");
  }
  if (v < min || v > max) {
    Fail(key, "value " + FormatNumber(v) + " is outside [" + FormatNumber(min) + ", " +
                  FormatNumber(max) + "]");
  }
  return v;
}

double YamlMap::Number(const std::string& key, double min, double max,
                       const FieldDoc& doc) const {
  Record(key, "number", "", true, RangeText(min, max), doc);
  return ReadNumber(key, min, max);
}

double YamlMap::Number(const std::string& key, double fallback, double min, double max,
                       const FieldDoc& doc) const {
  Record(key, "number", ExactNumber(fallback), false, RangeText(min, max), doc);
  read_keys_->insert(key);
  return Has(key) ? ReadNumber(key, min, max) : fallback;
}

int YamlMap::Int(const std::string& key, int fallback, int min, int max,
                 const FieldDoc& doc) const {
  Record(key, "integer", std::to_string(fallback), false, RangeText(min, max), doc);
  read_keys_->insert(key);
  if (!Has(key)) return fallback;
  const double v = ReadNumber(key, min, max);
  if (v != std::floor(v)) Fail(key, "expected a whole number");
  return static_cast<int>(v);
}

bool YamlMap::Bool(const std::string& key, bool fallback, const FieldDoc& doc) const {
  Record(key, "bool", fallback ? "true" : "false", false, "", doc);
  read_keys_->insert(key);
  if (!Has(key)) return fallback;
  bool v = false;
  if (!YAML::convert<bool>::decode(Get(key), v)) Fail(key, "expected true or false");
  return v;
}

std::string YamlMap::ReadString(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsScalar()) Fail(key, "expected a text value");
  return n.as<std::string>();
}

std::string YamlMap::String(const std::string& key, const FieldDoc& doc) const {
  Record(key, "text", "", true, "", doc);
  return ReadString(key);
}

std::string YamlMap::String(const std::string& key, const std::string& fallback,
                            const FieldDoc& doc) const {
  Record(key, "text", fallback, false, "", doc);
  read_keys_->insert(key);
  return Has(key) ? ReadString(key) : fallback;
}

std::string YamlMap::Choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& choices,
                            const FieldDoc& doc) const {
  std::string range;
  for (const std::string& c : choices) range += (range.empty() ? "" : " | ") + c;
  Record(key, "choice", fallback, fallback.empty(), range, doc);
  read_keys_->insert(key);
  const std::string v = Has(key) ? ReadString(key) : fallback;
  for (const std::string& c : choices) {
    if (v == c) return v;
  }
  Fail(key, "'" + v + "' is not one of: " + JoinChoices(choices));
}

std::vector<double> YamlMap::ReadNumbers(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list of numbers, e.g. [1, 2, 3]");
  std::vector<double> out;
  for (const YAML::Node& item : n) {
    double v = 0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, v) ||
        !std::isfinite(v)) {
      Fail(key, "expected a list of numbers, e.g. [1, 2, 3]");
    }
    if (std::abs(v) > kMaxListNumber) {
      Fail(key, "value " + FormatNumber(v) + " is outside [-" +
                    FormatNumber(kMaxListNumber) + ", " + FormatNumber(kMaxListNumber) +
                    "]");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> YamlMap::Numbers(const std::string& key, const FieldDoc& doc) const {
  Record(key, "list of numbers", "", !doc.default_is, "", doc);
  return ReadNumbers(key);
}

Eigen::Vector3d YamlMap::ReadVector3(const std::string& key) const {
  const std::vector<double> v = ReadNumbers(key);
  if (v.size() != 3) Fail(key, "expected three numbers [x, y, z]");
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d YamlMap::Vector3(const std::string& key, const FieldDoc& doc) const {
  Record(key, "[x, y, z]", "", true, "", doc);
  return ReadVector3(key);
}

Eigen::Vector3d YamlMap::Vector3(const std::string& key, const Eigen::Vector3d& fallback,
                                 const FieldDoc& doc) const {
  Record(key, "[x, y, z]", NumbersText({fallback.x(), fallback.y(), fallback.z()}), false,
         "", doc);
  read_keys_->insert(key);
  return Has(key) ? ReadVector3(key) : fallback;
}

YamlMap YamlMap::ReadMap(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsMap()) Fail(key, "expected a mapping of fields");
  YamlMap child(n, file_, FieldPath(key));
  child.log_ = log_;
  return child;
}

YamlMap YamlMap::Map(const std::string& key, const FieldDoc& doc) const {
  Record(key, "mapping", "", true, "", doc);
  return ReadMap(key);
}

YamlMap YamlMap::MapOrEmpty(const std::string& key, const FieldDoc& doc) const {
  Record(key, "mapping", "", false, "", doc);
  read_keys_->insert(key);
  if (Has(key)) return ReadMap(key);
  YamlMap empty(YAML::Node(YAML::NodeType::Map), file_, FieldPath(key));
  empty.log_ = log_;
  return empty;
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key, const FieldDoc& doc) const {
  Record(key, "list of mappings", "", false, "", doc);
  read_keys_->insert(key);
  std::vector<YamlMap> out;
  if (!Has(key)) return out;
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "expected a list of mappings");
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string path = FieldPath(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      throw InputError(InputLocation{*file_, n[i].Mark().line + 1, 0, path},
                       "expected a mapping of fields");
    }
    out.push_back(YamlMap(n[i], file_, path));
    out.back().log_ = log_;
  }
  return out;
}

void YamlMap::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (read_keys_->count(key) == 0) {
      std::vector<std::string> known(read_keys_->begin(), read_keys_->end());
      Fail(key, "unknown field (known here: " + JoinChoices(known) + ")");
    }
  }
}

}  // namespace ptisim::slam
