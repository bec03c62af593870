#pragma once
// GNSS fixes, as the simulator's receiver writes them (gnss.csv) and as the
// SLAM may read them: a drone's civilian receiver, used by slam/geo only to
// choose between association hypotheses (gnss_prior.h), never as a position.
// Lives in slam/core so both sides share the one definition of the format.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "slam/core/geodetic.h"
#include "slam/core/time.h"

namespace ptisim::slam {

struct GnssFix {
  TimestampNs t_ns = 0;                             // on the sequence's clock
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();  // antenna, in the writer's ENU frame
  Wgs84 wgs84;                                      // the same in WGS84
  double accuracy_horizontal_m = 0.0;               // reported 1-sigma
  double accuracy_vertical_m = 0.0;
};

// The exact header line of gnss.csv.
extern const char* const kGnssCsvHeader;

// gnss.csv: the header, then "t_ns,latitude_deg,longitude_deg,altitude_m,
// east_m,north_m,up_m,accuracy_h_m,accuracy_v_m" per fix.
std::string GnssCsv(const std::vector<GnssFix>& fixes);

// Parses gnss.csv text; `file_name` names it in errors. Throws InputError
// naming file, line and field: wrong header, wrong column count, a time that
// is not an integer or does not increase strictly, a non-numeric or
// non-finite value, latitude or longitude out of range, a negative accuracy.
// Blank lines are skipped; CRLF line ends are accepted; no fixes is fine.
std::vector<GnssFix> ParseGnssCsv(const std::string& text, const std::string& file_name);
// Reads gnss.csv at `path`; see ParseGnssCsv.
std::vector<GnssFix> ReadGnssCsv(const std::string& path);

}  // namespace ptisim::slam
