#include "slam/geo/survey.h"

#include <climits>
#include <cmath>
#include <set>
#include <sstream>

#include "slam/core/check.h"
#include "slam/core/csv.h"
#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {

const char* const kSurveyCsvHeader =
    "instance,name,class,east_m,north_m,up_m,sigma_m,latitude_deg,longitude_deg,"
    "altitude_m";

namespace {

constexpr int kColumns = 10;
constexpr int kMinRows = 3;  // Umeyama needs 3 pairs (Section 3.3)
// A row whose WGS84 lies farther than this from its ENU (with the common
// origin) is inconsistent. PTI-Sim writes 9 decimals of a degree (0.1 mm) and
// 4 of a metre of altitude, so good rows agree to well under a millimetre.
constexpr double kMaxRowResidualM = 0.005;

const char* const kFieldNames[kColumns] = {
    "instance", "name",    "class",        "east_m",        "north_m",
    "up_m",     "sigma_m", "latitude_deg", "longitude_deg", "altitude_m"};

[[noreturn]] void Fail(const std::string& file, int line, const std::string& field,
                       const std::string& what) {
  InputLocation where;
  where.file = file;
  where.line = line;
  where.field = field;
  throw InputError(where, what);
}

std::string Trim(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const size_t last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

// A finite double, the whole field (locale-independent).
double ParseNumber(const std::string& text, const std::string& file, int line,
                   int column) {
  InputLocation where;
  where.file = file;
  where.line = line;
  where.field = kFieldNames[column];
  return ParseCsvNumber(text, where);
}

int ParseInstance(const std::string& text, const std::string& file, int line) {
  return static_cast<int>(
      ParseCsvInteger(text, InputLocation{file, line, 0, "instance"}, INT_MIN, INT_MAX));
}

SurveyedObject ParseRow(const std::vector<std::string>& f, const std::string& file,
                        int line) {
  SurveyedObject o;
  o.instance = ParseInstance(f[0], file, line);
  o.name = Trim(f[1]);
  o.class_name = Trim(f[2]);
  if (o.name.empty()) Fail(file, line, "name", "empty");
  if (o.class_name.empty()) Fail(file, line, "class", "empty");
  double v[kColumns];
  for (int c = 3; c < kColumns; ++c) v[c] = ParseNumber(f[c], file, line, c);
  o.enu_m = Eigen::Vector3d(v[3], v[4], v[5]);
  o.sigma_m = v[6];
  if (o.sigma_m < 0.0) Fail(file, line, "sigma_m", "negative survey error");
  o.wgs84 = Wgs84{v[7], v[8], v[9]};
  if (std::abs(o.wgs84.latitude_deg) > 90.0)
    Fail(file, line, "latitude_deg", "outside [-90, 90]");
  if (std::abs(o.wgs84.longitude_deg) > 180.0)
    Fail(file, line, "longitude_deg", "outside [-180, 180]");
  return o;
}

}  // namespace

Wgs84 RecoverEnuOrigin(const std::vector<SurveyedObject>& objects, double* max_residual_m,
                       int* worst_row) {
  PTISIM_CHECK(!objects.empty());
  // First guess: the origin lies at -enu of the first row, measured in that
  // row's own tangent plane (exact but for the tilt between the two planes).
  Wgs84 origin = EnuFrame(objects[0].wgs84).ToWgs84(-objects[0].enu_m);
  // Fixed-point refinement: moving the origin by d (in its ENU) moves every
  // point by about -d, so shift it by the mean residual until that vanishes.
  for (int iteration = 0; iteration < 10; ++iteration) {
    const EnuFrame frame(origin);
    Eigen::Vector3d mean_residual = Eigen::Vector3d::Zero();
    for (const SurveyedObject& o : objects)
      mean_residual += frame.FromWgs84(o.wgs84) - o.enu_m;
    mean_residual /= static_cast<double>(objects.size());
    origin = frame.ToWgs84(mean_residual);
    if (mean_residual.norm() < 1e-9) break;
  }
  const EnuFrame frame(origin);
  double worst = 0.0;
  int worst_index = 0;
  for (size_t i = 0; i < objects.size(); ++i) {
    const double r = (frame.FromWgs84(objects[i].wgs84) - objects[i].enu_m).norm();
    if (r > worst) {
      worst = r;
      worst_index = static_cast<int>(i);
    }
  }
  if (max_residual_m != nullptr) *max_residual_m = worst;
  if (worst_row != nullptr) *worst_row = worst_index;
  return origin;
}

Survey ParseSurvey(const std::string& text, const std::string& file_name) {
  Survey survey;
  std::vector<int> row_lines;
  std::set<int> instances;
  for (const CsvRow& row : ReadCsvRows(text, file_name, kSurveyCsvHeader)) {
    SurveyedObject object = ParseRow(row.fields, file_name, row.line);
    if (!instances.insert(object.instance).second)
      Fail(file_name, row.line, "instance",
           "duplicate instance " + std::to_string(object.instance));
    survey.objects.push_back(std::move(object));
    row_lines.push_back(row.line);
  }
  if (static_cast<int>(survey.objects.size()) < kMinRows)
    Fail(file_name, 0, "",
         "need at least " + std::to_string(kMinRows) + " surveyed objects, got " +
             std::to_string(survey.objects.size()));
  double worst_m = 0.0;
  int worst_row = 0;
  survey.origin = RecoverEnuOrigin(survey.objects, &worst_m, &worst_row);
  if (worst_m > kMaxRowResidualM) {
    std::ostringstream what;
    what << "WGS84 and ENU disagree by " << worst_m
         << " m with the ENU origin fitted to all rows";
    Fail(file_name, row_lines[worst_row], "latitude_deg", what.str());
  }
  return survey;
}

Survey ReadSurvey(const std::string& path) {
  return ParseSurvey(ReadTextFile(path), path);
}

}  // namespace ptisim::slam
