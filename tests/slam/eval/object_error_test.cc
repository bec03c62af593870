#include "slam/eval/object_error.h"

#include <gtest/gtest.h>

#include "slam/core/error.h"

namespace ptisim::slam {
namespace {

std::vector<TruthObject> ThreeObjects() {
  return {{3, "a", "insulator", {0, 0, 0}},
          {6, "b", "insulator", {1, 0, 0}},
          {9, "c", "insulator", {0, 2, 0}}};
}

TEST(EvaluateObjects, ScoresEachEstimateAgainstItsNearestTrueObject) {
  const ObjectEvaluation e =
      EvaluateObjects({{1, {0.03, 0, 0}}, {2, {1, 0.04, 0}}}, ThreeObjects(), 0.3);
  ASSERT_EQ(e.rows.size(), 2u);
  EXPECT_EQ(e.rows[0].truth_instance, 3);
  EXPECT_NEAR(e.rows[0].error_m, 0.03, 1e-12);
  EXPECT_EQ(e.rows[1].truth_instance, 6);
  EXPECT_EQ(e.mapped, 2);
  EXPECT_EQ(e.duplicates, 0);
  EXPECT_EQ(e.ghosts, 0);
  EXPECT_NEAR(e.error.rmse, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2), 1e-12);
}

TEST(EvaluateObjects, CountsDuplicatesAndGhostsAndKeepsTheClosestEstimate) {
  const ObjectEvaluation e = EvaluateObjects(
      {{1, {0.10, 0, 0}}, {2, {0.02, 0, 0}}, {3, {5, 5, 5}}}, ThreeObjects(), 0.3);
  EXPECT_EQ(e.duplicates, 1);
  EXPECT_EQ(e.ghosts, 1);
  EXPECT_EQ(e.mapped, 1);
  EXPECT_TRUE(e.rows[0].duplicate);
  EXPECT_FALSE(e.rows[1].duplicate);
  EXPECT_EQ(e.rows[2].truth_instance, 0);
  EXPECT_NEAR(e.error.rmse, 0.02, 1e-12);  // the closer of the two estimates
}

TEST(ParseTruthObjects, ReadsRowsOfOneClass) {
  const std::string text =
      "instance,name,class,east_m,north_m,up_m,length_m\n"
      "1,tower,tower,0,0,1,2\n"
      "3,insulator_0,insulator,-0.95,0.03,1.54,0.3\n";
  const std::vector<TruthObject> objects =
      ParseTruthObjects(text, "objects.csv", "insulator");
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].instance, 3);
  EXPECT_EQ(objects[0].name, "insulator_0");
  EXPECT_DOUBLE_EQ(objects[0].position.z(), 1.54);
}

TEST(ParseTruthObjects, NamesTheLineAndFieldOfABadValue) {
  const std::string text =
      "instance,name,class,east_m,north_m,up_m\n3,a,insulator,1,x,2\n";
  try {
    ParseTruthObjects(text, "objects.csv", "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("objects.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("2"), std::string::npos) << what;
    EXPECT_NE(what.find("north_m"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace ptisim::slam
