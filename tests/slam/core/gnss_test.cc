#include "slam/core/gnss.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/testing/expect_input_error.h"

#include "slam/core/error.h"

namespace ptisim::slam {
namespace {

const std::string kHeader = std::string(kGnssCsvHeader) + "\n";
const std::string kRow =
    "200000000,46.000000100,7.000000200,1500.5000,1.2500,-3.5000,14.7500,3.000,5.000\n";

std::vector<GnssFix> TwoFixes() {
  GnssFix a;
  a.t_ns = 0;
  a.wgs84 = {46.123456789, 7.987654321, 612.3456};
  a.enu_m = {1.2345, -6.789, 13.5};
  a.accuracy_horizontal_m = 3.0;
  a.accuracy_vertical_m = 5.0;
  GnssFix b = a;
  b.t_ns = 200000000;
  b.enu_m.x() += 0.25;
  return {a, b};
}

TEST(GnssCsv, RoundTripsAtTheWrittenPrecision) {
  const std::vector<GnssFix> fixes = TwoFixes();
  const std::string text = GnssCsv(fixes);
  const std::vector<GnssFix> back = ParseGnssCsv(text, "gnss.csv");
  ASSERT_EQ(back.size(), fixes.size());
  for (size_t k = 0; k < fixes.size(); ++k) {
    EXPECT_EQ(back[k].t_ns, fixes[k].t_ns);
    EXPECT_NEAR(back[k].wgs84.latitude_deg, fixes[k].wgs84.latitude_deg, 1e-9);
    EXPECT_NEAR(back[k].wgs84.longitude_deg, fixes[k].wgs84.longitude_deg, 1e-9);
    EXPECT_NEAR(back[k].wgs84.altitude_m, fixes[k].wgs84.altitude_m, 1e-4);
    EXPECT_LT((back[k].enu_m - fixes[k].enu_m).norm(), 1e-4);
    EXPECT_EQ(back[k].accuracy_horizontal_m, 3.0);
    EXPECT_EQ(back[k].accuracy_vertical_m, 5.0);
  }
  EXPECT_EQ(GnssCsv(back), text);  // and writes back byte for byte
  EXPECT_TRUE(ParseGnssCsv(kHeader, "gnss.csv").empty());  // no fixes is fine
  EXPECT_EQ(ParseGnssCsv(kHeader + "\r\n" + kRow, "gnss.csv").size(), 1u);
}

// Expects ParseGnssCsv to throw naming `line` and `field` (may be empty).
void ExpectError(const std::string& text, int line, const std::string& field,
                 const std::string& words) {
  testing::ExpectInputErrorAt([&] { ParseGnssCsv(text, "gnss.csv"); }, "gnss.csv", line,
                              field, words);
}

TEST(GnssCsv, BadInputNamesLineAndField) {
  ExpectError("", 0, "", "empty file");
  ExpectError("t,lat,lon\n", 1, "", "wrong header");
  ExpectError(kHeader + "1,2,3\n", 2, "", "expected 9 columns, got 3");
  ExpectError(kHeader + "0.5" + kRow.substr(kRow.find(',')), 2, "t_ns", "not an integer");
  ExpectError(kHeader + kRow + kRow, 3, "t_ns", "increase strictly");
  ExpectError(kHeader + "0,95.0,7.0,1.0,0,0,0,1,1\n", 2, "latitude_deg", "outside");
  ExpectError(kHeader + "0,45.0,-181,1.0,0,0,0,1,1\n", 2, "longitude_deg", "outside");
  ExpectError(kHeader + "0,45.0,7.0,nan,0,0,0,1,1\n", 2, "altitude_m", "");
  ExpectError(kHeader + "0,45.0,7.0,1.0,0,x,0,1,1\n", 2, "north_m", "");
  ExpectError(kHeader + "0,45.0,7.0,1.0,0,0,0,-1,1\n", 2, "accuracy_h_m", "negative");
  ExpectError(kHeader + "0,45.0,7.0,1.0,0,0,0,1,-0.5\n", 2, "accuracy_v_m", "negative");
}

}  // namespace
}  // namespace ptisim::slam
