#include "slam/geo/survey.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/testing/expect_input_error.h"

#include "slam/core/error.h"

namespace fs = std::filesystem;

namespace ptisim::slam {
namespace {

// survey.csv of the miniature_t_tower scene as PTI-Sim wrote it (seed 1,
// sigma 2 cm); its scene anchor, the ENU origin, is (30.5284, 114.3566, 42).
const char* const kSimulatorSurvey =
    "instance,name,class,east_m,north_m,up_m,sigma_m,latitude_deg,longitude_deg,"
    "altitude_m\n"
    "3,insulator_0,insulator,-0.93519,-0.01558,1.54340,0.0200,30.528399859,114.356590256,"
    "43.5434\n"
    "6,insulator_1,insulator,0.94870,-0.00553,1.53601,0.0200,30.528399950,114.356609885,"
    "43.5360\n"
    "9,insulator_2,insulator,-0.02223,-0.54268,1.87681,0.0200,30.528395105,114.356599768,"
    "43.8768\n"
    "13,stand_w1_insulator,insulator,-1.59054,-0.25262,1.15518,0.0200,30.528397721,"
    "114.356583427,43.1552\n"
    "17,stand_w2_insulator,insulator,-1.61264,0.26499,1.01543,0.0200,30.528402390,"
    "114.356583197,43.0154\n"
    "21,stand_e1_insulator,insulator,1.59887,-0.25821,0.98139,0.0200,30.528397671,"
    "114.356616660,42.9814\n"
    "25,stand_e2_insulator,insulator,1.59756,0.26603,1.16438,0.0200,30.528402400,"
    "114.356616646,43.1644\n";

// One row in PTI-Sim's format for an ENU point about `frame`.
std::string Row(int instance, const EnuFrame& frame, const Eigen::Vector3d& enu) {
  const Wgs84 g = frame.ToWgs84(enu);
  char line[256];
  std::snprintf(line, sizeof(line),
                "%d,obj_%d,insulator,%.5f,%.5f,%.5f,0.0200,%.9f,%.9f,%.4f\n", instance,
                instance, enu.x(), enu.y(), enu.z(), g.latitude_deg, g.longitude_deg,
                g.altitude_m);
  return line;
}

// A valid survey of a 40 m span far from the equator, plus one extra row.
std::string ValidText(const std::string& extra = "") {
  const EnuFrame frame(Wgs84{47.3769, 8.5417, 408.0});
  std::string text = std::string(kSurveyCsvHeader) + "\n";
  text += Row(1, frame, {-20.0, 3.0, 14.0});
  text += Row(2, frame, {18.5, -2.0, 14.5});
  text += Row(3, frame, {0.5, 1.0, 22.0});
  return text + extra;
}

// Expects ParseSurvey to throw naming `line` and `field` (may be empty).
void ExpectInputError(const std::string& text, int line, const std::string& field,
                      const std::string& words) {
  testing::ExpectInputErrorAt([&] { ParseSurvey(text, "survey.csv"); }, "survey.csv",
                              line, field, words);
}

TEST(Survey, ParsesSimulatorOutputAndRecoversTheAnchor) {
  const Survey s = ParseSurvey(kSimulatorSurvey, "survey.csv");
  ASSERT_EQ(s.objects.size(), 7u);
  EXPECT_EQ(s.objects[3].instance, 13);
  EXPECT_EQ(s.objects[3].name, "stand_w1_insulator");
  EXPECT_EQ(s.objects[3].class_name, "insulator");
  EXPECT_DOUBLE_EQ(s.objects[3].enu_m.y(), -0.25262);
  EXPECT_DOUBLE_EQ(s.objects[3].sigma_m, 0.02);
  EXPECT_DOUBLE_EQ(s.objects[3].wgs84.longitude_deg, 114.356583427);
  // The origin comes back to the precision of the file (0.1 mm).
  const EnuFrame anchor(Wgs84{30.5284, 114.3566, 42.0});
  const double origin_error_m = anchor.FromWgs84(s.origin).norm();
  std::printf("recovered anchor off by %.2e m\n", origin_error_m);
  EXPECT_LT(origin_error_m, 2e-4);
  const EnuFrame recovered(s.origin);
  for (const SurveyedObject& o : s.objects)
    EXPECT_LT((recovered.FromWgs84(o.wgs84) - o.enu_m).norm(), 3e-4) << o.name;
}

TEST(Survey, RecoversAnOriginFarFromTheRows) {
  // Rows 300-400 m from the origin, where the tangent planes of a row and of
  // the origin differ by 60 microradians: the first guess is off by about
  // d^2 / R = 2 cm, and the refinement brings it to the file's precision.
  const Wgs84 origin{47.3769, 8.5417, 408.0};
  const EnuFrame truth(origin);
  std::string text = std::string(kSurveyCsvHeader) + "\n";
  text += Row(1, truth, {-300.0, 250.0, 14.0});
  text += Row(2, truth, {-280.5, 262.0, 14.5});
  text += Row(3, truth, {-290.5, 255.0, 22.0});
  const Survey s = ParseSurvey(text, "survey.csv");
  const double first_guess_m =
      truth.FromWgs84(EnuFrame(s.objects[0].wgs84).ToWgs84(-s.objects[0].enu_m)).norm();
  const double error_m = truth.FromWgs84(s.origin).norm();
  std::printf("origin 390 m away: first guess off %.4f m, recovered off %.2e m\n",
              first_guess_m, error_m);
  EXPECT_GT(first_guess_m, 0.005);
  EXPECT_LT(error_m, 2e-4);
}

TEST(Survey, ReadsAFileAndNamesAMissingOne) {
  const fs::path dir = fs::temp_directory_path() / "ptisim_survey_test";
  fs::create_directories(dir);
  const std::string path = (dir / "survey.csv").string();
  std::ofstream(path) << kSimulatorSurvey;
  EXPECT_EQ(ReadSurvey(path).objects.size(), 7u);
  const std::string missing = (dir / "missing.csv").string();
  try {
    ReadSurvey(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
  }
}

TEST(Survey, AcceptsCrlfAndBlankLines) {
  std::string text = ValidText();
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(ParseSurvey(crlf + "\r\n\r\n", "survey.csv").objects.size(), 3u);
}

TEST(Survey, BadInputNamesLineAndField) {
  ExpectInputError("instance,name,class,east,north,up\n", 1, "", "wrong header");
  ExpectInputError("", 0, "", "empty file");
  ExpectInputError(ValidText("4,a,insulator,1,2,3,0.02,47.3,8.5\n"), 5, "", "10 columns");
  ExpectInputError(ValidText("4,a,insulator,1,2,3,0.02,47.3,8.5,400,9\n"), 5, "",
                   "got 11");
  ExpectInputError(ValidText("4,a,insulator,1,two,3,0.02,47.3,8.5,400\n"), 5, "north_m",
                   "not a number");
  ExpectInputError(ValidText("4,a,insulator,1,2,nan,0.02,47.3,8.5,400\n"), 5, "up_m",
                   "not finite");
  ExpectInputError(ValidText("4,a,insulator,1,2,3,0.02,47.3,inf,400\n"), 5,
                   "longitude_deg", "not finite");
  ExpectInputError(ValidText("4,a,insulator,1,2,3,-0.02,47.3,8.5,400\n"), 5, "sigma_m",
                   "negative");
  ExpectInputError(ValidText("4,a,insulator,1,2,3,0.02,97.3,8.5,400\n"), 5,
                   "latitude_deg", "outside");
  ExpectInputError(ValidText("x4,a,insulator,1,2,3,0.02,47.3,8.5,400\n"), 5, "instance",
                   "not an integer");
  ExpectInputError(ValidText("4,,insulator,1,2,3,0.02,47.3,8.5,400\n"), 5, "name",
                   "empty");
  ExpectInputError(ValidText("2,a,insulator,1,2,3,0.02,47.3,8.5,400\n"), 5, "instance",
                   "duplicate instance 2");
  const std::string two_rows = ValidText().substr(0, ValidText().rfind("3,obj_3"));
  ExpectInputError(two_rows, 0, "", "at least 3");
}

TEST(Survey, RowWhoseWgs84DisagreesWithItsEnuIsNamed) {
  // Row 4 says 1 m east of where its WGS84 puts it.
  const EnuFrame frame(Wgs84{47.3769, 8.5417, 408.0});
  std::string bad = Row(4, frame, {5.0, 5.0, 10.0});
  bad.replace(bad.find("5.00000"), 7, "6.00000");
  ExpectInputError(ValidText(bad), 5, "latitude_deg", "disagree");
  // A centimetre-level slip is still caught; the file's own rounding is not.
  std::string slip = Row(4, frame, {5.0, 5.0, 10.0});
  slip.replace(slip.find("10.00000"), 8, "10.01000");
  ExpectInputError(ValidText(slip), 5, "latitude_deg", "disagree");
  EXPECT_EQ(ParseSurvey(ValidText(Row(4, frame, {5.0, 5.0, 10.0})), "s").objects.size(),
            4u);
}

}  // namespace
}  // namespace ptisim::slam
