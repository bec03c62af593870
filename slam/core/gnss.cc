#include "slam/core/gnss.h"

#include <cmath>
#include <cstdio>

#include "slam/core/csv.h"
#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {

const char* const kGnssCsvHeader =
    "t_ns,latitude_deg,longitude_deg,altitude_m,east_m,north_m,up_m,accuracy_h_m,"
    "accuracy_v_m";

namespace {

constexpr int kColumns = 9;  // of kGnssCsvHeader
const char* const kFieldNames[kColumns] = {"t_ns",       "latitude_deg", "longitude_deg",
                                           "altitude_m", "east_m",       "north_m",
                                           "up_m",       "accuracy_h_m", "accuracy_v_m"};

[[noreturn]] void Fail(const std::string& file, int line, const std::string& field,
                       const std::string& what) {
  throw InputError(InputLocation{file, line, 0, field}, what);
}

GnssFix ParseRow(const std::vector<std::string>& f, const std::string& file, int line) {
  GnssFix fix;
  fix.t_ns = ParseCsvInteger(f[0], InputLocation{file, line, 0, "t_ns"});
  double v[kColumns];
  for (int c = 1; c < kColumns; ++c)
    v[c] = ParseCsvNumber(f[c], InputLocation{file, line, 0, kFieldNames[c]});
  fix.wgs84 = Wgs84{v[1], v[2], v[3]};
  if (std::abs(fix.wgs84.latitude_deg) > 90.0)
    Fail(file, line, "latitude_deg", "outside [-90, 90]");
  if (std::abs(fix.wgs84.longitude_deg) > 180.0)
    Fail(file, line, "longitude_deg", "outside [-180, 180]");
  fix.enu_m = Eigen::Vector3d(v[4], v[5], v[6]);
  fix.accuracy_horizontal_m = v[7];
  fix.accuracy_vertical_m = v[8];
  if (v[7] < 0.0) Fail(file, line, "accuracy_h_m", "negative accuracy");
  if (v[8] < 0.0) Fail(file, line, "accuracy_v_m", "negative accuracy");
  return fix;
}

}  // namespace

std::string GnssCsv(const std::vector<GnssFix>& fixes) {
  std::string text = std::string(kGnssCsvHeader) + "\n";
  char line[256];
  for (const GnssFix& f : fixes) {
    std::snprintf(line, sizeof(line), "%lld,%.9f,%.9f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f\n",
                  static_cast<long long>(f.t_ns), f.wgs84.latitude_deg,
                  f.wgs84.longitude_deg, f.wgs84.altitude_m, f.enu_m.x(), f.enu_m.y(),
                  f.enu_m.z(), f.accuracy_horizontal_m, f.accuracy_vertical_m);
    text += line;
  }
  return text;
}

std::vector<GnssFix> ParseGnssCsv(const std::string& text, const std::string& file_name) {
  std::vector<GnssFix> fixes;
  for (const CsvRow& row : ReadCsvRows(text, file_name, kGnssCsvHeader)) {
    GnssFix fix = ParseRow(row.fields, file_name, row.line);
    if (!fixes.empty() && fix.t_ns <= fixes.back().t_ns)
      Fail(file_name, row.line, "t_ns", "times must increase strictly");
    fixes.push_back(fix);
  }
  return fixes;
}

std::vector<GnssFix> ReadGnssCsv(const std::string& path) {
  return ParseGnssCsv(ReadTextFile(path), path);
}

}  // namespace ptisim::slam
