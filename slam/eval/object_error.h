#pragma once
// Scoring a map of objects against the exact ones (Tables 3, 4 and 9 of the
// paper measure object and geo-positioning error this way): every estimated
// object goes to its nearest true object; a true object claimed more than
// once has duplicates, an estimate far from every true object is a ghost.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "slam/eval/trajectory_error.h"

namespace ptisim::slam {

// A true object (PTI-Sim's objects.csv row).
struct TruthObject {
  int instance = 0;
  std::string name;
  std::string class_name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centroid, world (ENU), m
};

// The rows of objects.csv text (header `instance,name,class,east_m,north_m,
// up_m,...`) of class `class_name` ("" for all); InputError naming file,
// line and field on malformed text.
std::vector<TruthObject> ParseTruthObjects(const std::string& text,
                                           const std::string& file,
                                           const std::string& class_name);

// One estimated object scored.
struct ObjectErrorRow {
  int object_id = 0;
  int truth_instance = 0;  // nearest true object; 0 for a ghost
  std::string truth_name;
  double error_m = 0.0;    // distance to it, m
  bool duplicate = false;  // another estimate of the same true object is closer
};

struct ObjectEvaluation {
  std::vector<ObjectErrorRow> rows;  // one per estimate, in input order
  int estimated = 0;                 // estimates scored
  int truth = 0;                     // true objects offered
  int mapped = 0;                    // true objects with at least one estimate
  int duplicates = 0;                // estimates beyond the first of a true object
  int ghosts = 0;                    // estimates farther than the ghost radius from all
  ErrorStats error;                  // over the closest estimate of each mapped object
};

// Scores `estimated` (id, position in the truth frame) against `truth`.
ObjectEvaluation EvaluateObjects(
    const std::vector<std::pair<int, Eigen::Vector3d>>& estimated,
    const std::vector<TruthObject>& truth, double ghost_radius_m);

}  // namespace ptisim::slam
