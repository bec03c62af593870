#pragma once
// Strict, located reading of YAML configuration (scenes, plans, lighting,
// SLAM settings). Every value is read through a YamlMap that knows its file
// and dotted path, so a bad value throws InputError naming file, line and
// field; Finish() rejects fields nobody read (typos).
//
// A reader's calls are also the one definition of each field: key, default,
// range and meaning (FieldDoc). Read with a FieldLog attached (Describe), a
// reader records every field it reads, and the reference pages
// (docs/configuration.md, scenes/slam/pti_slam.yaml: slam/core/field_docs.h)
// are generated from that record.

#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "slam/core/error.h"

namespace ptisim::slam {

// A `--set key=value` override: dotted path into the document and a YAML
// scalar or flow value ("3.5", "[1, 2, 3]", "true").
struct YamlOverride {
  std::string key;
  std::string value;
};

// Parses "a.b.c=value"; throws InputError naming the option when malformed.
YamlOverride ParseOverride(const std::string& text);
// Throws InputError for the first override that no loader of the command
// will read: its key must be one of `prefixes` ("scene.", "slam.") followed
// by a field name. The error lists the prefixes.
void CheckOverridePrefixes(const std::vector<YamlOverride>& overrides,
                           const std::vector<std::string>& prefixes);

// What a reader says of a field beside its key, default and range: its
// meaning, and the default in words when it is not a constant (another
// field's value, say).
struct FieldDoc {
  FieldDoc() = default;
  FieldDoc(const char* meaning) : meaning(meaning) {}  // NOLINT: implicit on purpose
  FieldDoc(const char* meaning, const char* default_is)
      : meaning(meaning), default_is(default_is) {}
  const char* meaning = "";
  const char* default_is = nullptr;
};

// One field as a reader declared it.
struct FieldRecord {
  std::string path;           // dotted from the root; list items as "stands[].name"
  std::string type;           // number, integer, bool, text, choice, [x, y, z], ...
  std::string default_value;  // as YAML would write it; "" when required
  bool required = false;
  std::string range;    // "[1, 100]", "ceramic | glass", or ""
  std::string meaning;  // FieldDoc::meaning
  bool default_in_words = false;  // default_value is FieldDoc::default_is
};
// The fields a reader read, in the order it read them, each once.
using FieldLog = std::vector<FieldRecord>;

// The logs of several example documents read by one reader (each reaching
// other branches) as one: each path once, as the first log holding it
// records it. A path new to the merged log goes right after the field that
// precedes it in its own log, so the merged log keeps the reading order.
FieldLog MergeFieldLogs(const std::vector<FieldLog>& logs);

// A list of numbers as the generated reference writes a default: "[0, 2.5]",
// each number the shortest text that reads back exactly.
std::string NumbersText(const std::vector<double>& values);

class YamlMap {
 public:
  // Loads `path`, applies overrides whose key starts with `override_prefix`
  // (the prefix is stripped: "plan." for a flight plan), and returns the root
  // mapping. Throws InputError on a missing, empty or non-regular file, a
  // syntax error, or a key given twice in one mapping (both lines named).
  static YamlMap Load(const std::string& path,
                      const std::vector<YamlOverride>& overrides = {},
                      const std::string& override_prefix = "");
  // Parses text (for tests and built-in defaults); `name` stands for the file.
  static YamlMap Parse(const std::string& text, const std::string& name,
                       const std::vector<YamlOverride>& overrides = {},
                       const std::string& override_prefix = "");
  // Parses text as Parse does, and records into `log` every field read
  // through the map and the maps it hands out.
  static YamlMap Describe(const std::string& text, const std::string& name,
                          std::shared_ptr<FieldLog> log);

  bool Has(const std::string& key) const;
  // Typed fields: the forms without a fallback are required, the others
  // optional. Numbers outside [min, max] are rejected with the allowed range
  // named. `doc` is the field's meaning, for the generated reference.
  double Number(const std::string& key, double min = -1e300, double max = 1e300,
                const FieldDoc& doc = {}) const;
  double Number(const std::string& key, double fallback, double min, double max,
                const FieldDoc& doc = {}) const;
  int Int(const std::string& key, int fallback, int min, int max,
          const FieldDoc& doc = {}) const;
  bool Bool(const std::string& key, bool fallback, const FieldDoc& doc = {}) const;
  std::string String(const std::string& key, const FieldDoc& doc = {}) const;
  std::string String(const std::string& key, const std::string& fallback,
                     const FieldDoc& doc = {}) const;
  // One of `choices`; the error lists them.
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices,
                     const FieldDoc& doc = {}) const;
  // Lists of numbers (Vector3, Numbers): every item finite and of magnitude
  // at most kMaxListNumber (positions within 1000 km of the origin; beyond,
  // single-precision rays lose the scene).
  static constexpr double kMaxListNumber = 1e6;
  Eigen::Vector3d Vector3(const std::string& key, const FieldDoc& doc = {}) const;
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback,
                          const FieldDoc& doc = {}) const;
  std::vector<double> Numbers(const std::string& key, const FieldDoc& doc = {}) const;
  // A nested mapping (required / empty when absent).
  YamlMap Map(const std::string& key, const FieldDoc& doc = {}) const;
  YamlMap MapOrEmpty(const std::string& key, const FieldDoc& doc = {}) const;
  // A sequence of mappings (empty when absent).
  std::vector<YamlMap> MapList(const std::string& key, const FieldDoc& doc = {}) const;

  // Throws InputError for the first field that was never read.
  void Finish() const;
  // Error at this map's location or at `key`'s.
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }

 private:
  YamlMap(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);
  // The root mapping of a parsed document, checked, with the overrides applied.
  static YamlMap FromRoot(YAML::Node root, const std::string& name,
                          const std::vector<YamlOverride>& overrides,
                          const std::string& override_prefix);
  YAML::Node Get(const std::string& key) const;  // marks the key as read
  // The unrecorded readers the public ones share.
  double ReadNumber(const std::string& key, double min, double max) const;
  std::string ReadString(const std::string& key) const;
  std::vector<double> ReadNumbers(const std::string& key) const;
  Eigen::Vector3d ReadVector3(const std::string& key) const;
  YamlMap ReadMap(const std::string& key) const;
  // Appends `key` to the log, if one is attached and the field is new to it.
  void Record(const std::string& key, const std::string& type,
              const std::string& default_value, bool required, const std::string& range,
              const FieldDoc& doc) const;
  InputLocation Where(const std::string& key) const;
  std::string FieldPath(const std::string& key) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;  // dotted path of this map, "" for the root
  std::shared_ptr<std::set<std::string>> read_keys_;
  std::shared_ptr<FieldLog> log_;  // null unless described
};

}  // namespace ptisim::slam
