#pragma once
// Surveyed prior positions of the components that geo-positioning uses
// (Section 3.3: "ENU coordinate of object OP_E"), read from survey.csv as
// PTI-Sim writes it (sim/dataset/objects_csv.h):
//   instance,name,class,east_m,north_m,up_m,sigma_m,latitude_deg,longitude_deg,altitude_m

#include <string>
#include <vector>

#include <Eigen/Core>

#include "slam/core/geodetic.h"

namespace ptisim::slam {

// One surveyed component.
struct SurveyedObject {
  int instance = 0;        // scene instance id, unique in the survey
  std::string name;        // e.g. "insulator_0"
  std::string class_name;  // e.g. "insulator"
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();  // east, north, up about `origin`, m
  double sigma_m = 0.0;  // survey error, per axis, metres (>= 0)
  Wgs84 wgs84;           // the same position in WGS84
};

// A whole survey: the objects and the origin of their ENU frame.
struct Survey {
  std::vector<SurveyedObject> objects;  // in file order
  Wgs84 origin;                         // origin of the ENU frame of `enu_m`
};

// The exact header line of survey.csv.
extern const char* const kSurveyCsvHeader;

// Reads survey.csv at `path`; see ParseSurvey. Throws InputError.
Survey ReadSurvey(const std::string& path);

// Parses survey.csv text; `file_name` names it in errors. Bad input throws
// InputError naming file, line and field: wrong header, wrong column count,
// empty name or class, non-numeric or non-finite value, negative sigma,
// latitude/longitude out of range, duplicate instance, fewer than 3 rows, or
// a row whose WGS84 and ENU disagree (by > 5 mm) with the ENU origin that
// the rows agree on. Blank lines are skipped; CRLF line ends are accepted.
Survey ParseSurvey(const std::string& text, const std::string& file_name);

// The ENU origin for which every row's WGS84 maps to its ENU coordinates, in
// the least-squares sense (mean residual driven to zero). `objects` must not
// be empty. Sets `max_residual_m` (if non-null) to the largest row residual
// and `worst_row` to its index.
Wgs84 RecoverEnuOrigin(const std::vector<SurveyedObject>& objects,
                       double* max_residual_m = nullptr, int* worst_row = nullptr);

}  // namespace ptisim::slam
