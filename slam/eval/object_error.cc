#include "slam/eval/object_error.h"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "slam/core/csv.h"
#include "slam/core/error.h"

namespace ptisim::slam {
std::vector<TruthObject> ParseTruthObjects(const std::string& text,
                                           const std::string& file,
                                           const std::string& class_name) {
  std::stringstream stream(text);
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  std::vector<TruthObject> objects;
  while (std::getline(stream, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCsvFields(line);
    if (header.empty()) {
      header = fields;
      const std::vector<std::string> expected = {"instance", "name",    "class",
                                                 "east_m",   "north_m", "up_m"};
      for (size_t i = 0; i < expected.size(); ++i) {
        if (i >= header.size() || header[i] != expected[i])
          throw InputError(
              InputLocation{file, line_number, static_cast<int>(i) + 1, "header"},
              "expected column '" + expected[i] + "'");
      }
      continue;
    }
    if (fields.size() != header.size())
      throw InputError(InputLocation{file, line_number, 0, "row"},
                       "has " + std::to_string(fields.size()) + " fields, the header " +
                           std::to_string(header.size()));
    if (!class_name.empty() && fields[2] != class_name) continue;
    TruthObject o;
    o.instance = static_cast<int>(
        ParseCsvNumber(fields[0], InputLocation{file, line_number, 1, "instance"}));
    o.name = fields[1];
    o.class_name = fields[2];
    for (int axis = 0; axis < 3; ++axis) {
      o.position[axis] = ParseCsvNumber(
          fields[3 + axis], InputLocation{file, line_number, 4 + axis, header[3 + axis]});
    }
    objects.push_back(o);
  }
  if (header.empty()) throw InputError(InputLocation{file, 1, 0, "header"}, "empty file");
  return objects;
}

ObjectEvaluation EvaluateObjects(
    const std::vector<std::pair<int, Eigen::Vector3d>>& estimated,
    const std::vector<TruthObject>& truth, double ghost_radius_m) {
  ObjectEvaluation e;
  e.estimated = static_cast<int>(estimated.size());
  e.truth = static_cast<int>(truth.size());
  std::map<int, size_t> closest;  // truth index -> row of its closest estimate
  for (const auto& [id, position] : estimated) {
    ObjectErrorRow row;
    row.object_id = id;
    double best = std::numeric_limits<double>::infinity();
    int best_index = -1;
    for (size_t t = 0; t < truth.size(); ++t) {
      const double d = (truth[t].position - position).norm();
      if (d < best) {
        best = d;
        best_index = static_cast<int>(t);
      }
    }
    row.error_m = best;
    if (best_index < 0 || best > ghost_radius_m) {
      ++e.ghosts;
    } else {
      row.truth_instance = truth[best_index].instance;
      row.truth_name = truth[best_index].name;
      const auto it = closest.find(best_index);
      if (it == closest.end()) {
        closest[best_index] = e.rows.size();
      } else {
        ++e.duplicates;
        ObjectErrorRow& other = e.rows[it->second];
        if (best < other.error_m) {
          other.duplicate = true;
          it->second = e.rows.size();
        } else {
          row.duplicate = true;
        }
      }
    }
    e.rows.push_back(row);
  }
  e.mapped = static_cast<int>(closest.size());
  std::vector<double> errors;
  for (const auto& [t, row] : closest) errors.push_back(e.rows[row].error_m);
  if (!errors.empty()) e.error = Summarize(errors);
  return e;
}

}  // namespace ptisim::slam
