#include "slam/geo/survey_association.h"

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/slam/geo/survey_layouts.h"

namespace ptisim::slam {
namespace {

using testing::MiniatureTower;
using testing::Points;
using testing::ToSlam;
using testing::TrueEnuFromSlam;

Survey MiniatureSurvey() {
  Survey survey;
  int instance = 1;
  for (const Eigen::Vector3d& p : MiniatureTower()) {
    SurveyedObject o;
    o.instance = instance++;
    o.class_name = "insulator";
    o.enu_m = p;
    survey.objects.push_back(o);
  }
  return survey;
}

int SameId(int id) { return id; }

// Object ids 1..7 at survey objects 0..6, 2 cm noise.
struct Objects {
  std::vector<int> ids = {1, 2, 3, 4, 5, 6, 7};
  Points slam =
      ToSlam(MiniatureTower(), {0, 1, 2, 3, 4, 5, 6}, TrueEnuFromSlam(), 0.02, 3);
};

std::map<int, int> AllSeven() {
  return {{1, 0}, {2, 1}, {3, 2}, {4, 3}, {5, 4}, {6, 5}, {7, 6}};
}

TEST(SurveyAssociation, DropsAPairThatStopsFittingWithTheSameObjects) {
  SurveyAssociation association(MiniatureSurvey(), "insulator", ObjectMatchingOptions());
  Objects objects;
  EXPECT_FALSE(association.Update(objects.ids, objects.slam, SameId));
  ASSERT_TRUE(association.match().ok()) << association.match().reason;
  EXPECT_EQ(association.SurveyOfObject(SameId), AllSeven());

  // Fusion moves object 7 half a metre off its string; no object appears
  // or goes. The pair must go, and the change is reported.
  objects.slam[6] =
      TrueEnuFromSlam().Inverse() * (MiniatureTower()[6] + Eigen::Vector3d(0, 0.5, 0));
  EXPECT_TRUE(association.Update(objects.ids, objects.slam, SameId));
  std::map<int, int> expected = AllSeven();
  expected.erase(7);
  EXPECT_EQ(association.SurveyOfObject(SameId), expected);
}

TEST(SurveyAssociation, AnAddedPairIsNoChange) {
  SurveyAssociation association(MiniatureSurvey(), "insulator", ObjectMatchingOptions());
  Objects objects;
  // First without object 5; survey 4 is then unpaired.
  std::vector<int> ids = objects.ids;
  Points slam = objects.slam;
  ids.erase(ids.begin() + 4);
  slam.erase(slam.begin() + 4);
  EXPECT_FALSE(association.Update(ids, slam, SameId));
  ASSERT_TRUE(association.match().ok()) << association.match().reason;
  EXPECT_EQ(association.SurveyOfObject(SameId).size(), 6u);

  // Object 5 appears: a pair is added, none is dropped.
  EXPECT_FALSE(association.Update(objects.ids, objects.slam, SameId));
  EXPECT_EQ(association.SurveyOfObject(SameId), AllSeven());
}

// The objects with object 7 and a later copy of it, object 8, at the given
// offsets (ENU) from string 6.
Points WithCopy(const Objects& objects, const Eigen::Vector3d& offset_7,
                const Eigen::Vector3d& offset_8) {
  const Sim3d slam_from_enu = TrueEnuFromSlam().Inverse();
  Points slam = objects.slam;
  slam[6] = slam_from_enu * (MiniatureTower()[6] + offset_7);
  slam.push_back(slam_from_enu * (MiniatureTower()[6] + offset_8));
  return slam;
}

TEST(SurveyAssociation, APairMovingToACopyOrThroughAMergeIsNoChange) {
  SurveyAssociation association(MiniatureSurvey(), "insulator", ObjectMatchingOptions());
  Objects objects;
  std::vector<int> ids = objects.ids;
  ids.push_back(8);
  const Eigen::Vector3d near(0.0, 0.02, 0.0), far(0.0, -0.06, 0.0);
  EXPECT_FALSE(association.Update(ids, WithCopy(objects, far, near), SameId));
  ASSERT_TRUE(association.match().ok()) << association.match().reason;
  std::map<int, int> expected = AllSeven();
  expected.erase(7);
  expected[8] = 6;  // the nearer copy
  EXPECT_EQ(association.SurveyOfObject(SameId), expected);

  // Fusion moves the copies: now object 7 is the nearer. The pair moves to
  // it, and nothing else changes.
  EXPECT_FALSE(association.Update(ids, WithCopy(objects, near, far), SameId));
  EXPECT_EQ(association.SurveyOfObject(SameId), AllSeven());

  // The object map merges the later copy into the earlier one (8 -> 7): the
  // pair lives on under the surviving id.
  EXPECT_FALSE(association.Update(ids, WithCopy(objects, far, near), SameId));
  const auto merged = [](int id) { return id == 8 ? 7 : id; };
  EXPECT_FALSE(association.Update(objects.ids, objects.slam, merged));
  EXPECT_EQ(association.SurveyOfObject(merged), AllSeven());
}

TEST(SurveyAssociation, AFailedReassociationKeepsTheLastGoodOne) {
  SurveyAssociation association(MiniatureSurvey(), "insulator", ObjectMatchingOptions());
  Objects objects;
  ASSERT_FALSE(association.Update(objects.ids, objects.slam, SameId));
  ASSERT_TRUE(association.match().ok());

  // Without the peak string (object 3) the layout is symmetric: ambiguous.
  std::vector<int> ids = objects.ids;
  Points slam = objects.slam;
  ids.erase(ids.begin() + 2);
  slam.erase(slam.begin() + 2);
  EXPECT_FALSE(association.Update(ids, slam, SameId));
  EXPECT_TRUE(association.match().ok());
  EXPECT_EQ(association.SurveyOfObject(SameId), AllSeven());

  // Before any good association, a failed one is what there is to report.
  SurveyAssociation fresh(MiniatureSurvey(), "insulator", ObjectMatchingOptions());
  EXPECT_FALSE(fresh.Update(ids, slam, SameId));
  EXPECT_TRUE(fresh.match().ambiguous) << fresh.match().reason;
  EXPECT_TRUE(fresh.SurveyOfObject(SameId).empty());
}

TEST(SurveyAssociation, MatchesOnlyTheSegmentedClass) {
  // The survey also lists a fitting 0.27 m above each string (its link),
  // first in the file: any of them could stand in for a string, but only
  // insulators are segmented. Pairs name the survey's own indices.
  Survey survey;
  for (const SurveyedObject& insulator : MiniatureSurvey().objects) {
    SurveyedObject link = insulator;
    link.class_name = "fitting";
    link.enu_m.z() += 0.27;
    survey.objects.insert(survey.objects.begin(), link);
    survey.objects.push_back(insulator);
  }
  SurveyAssociation association(survey, "insulator", ObjectMatchingOptions());
  Objects objects;
  EXPECT_FALSE(association.Update(objects.ids, objects.slam, SameId));
  ASSERT_TRUE(association.match().ok()) << association.match().reason;
  std::map<int, int> expected;
  for (const auto& [id, index] : AllSeven()) expected[id] = index + 7;
  EXPECT_EQ(association.SurveyOfObject(SameId), expected);

  // Every class: the links are the strings' layout shifted up, which a
  // Sim(3) absorbs, so the association cannot tell which it sees.
  SurveyAssociation any(survey, "", ObjectMatchingOptions());
  any.Update(objects.ids, objects.slam, SameId);
  EXPECT_TRUE(any.match().ambiguous) << any.match().reason;

  // A class the survey does not list: nothing to match, and the reason says so.
  SurveyAssociation none(survey, "tower", ObjectMatchingOptions());
  EXPECT_FALSE(none.Update(objects.ids, objects.slam, SameId));
  EXPECT_FALSE(none.match().ok());
  EXPECT_NE(none.match().reason.find("0 surveyed"), std::string::npos)
      << none.match().reason;
}

// The T-tower's strings fit two assignments; fixes along the camera's
// track (here exact but for a 4 m offset) let the association choose.
TEST(SurveyAssociation, GnssChoosesBetweenTheTTowersTwoAssignments) {
  Survey survey;
  for (const Eigen::Vector3d& p : testing::TTower35kv()) {
    SurveyedObject o;
    o.instance = static_cast<int>(survey.objects.size()) + 1;
    o.class_name = "insulator";
    o.enu_m = p;
    survey.objects.push_back(o);
  }
  const std::vector<int> ids = {11, 12, 13};
  const Points slam =
      ToSlam(testing::TTower35kv(), {0, 1, 2}, TrueEnuFromSlam(), 0.01, 5);

  SurveyAssociation alone(survey, "insulator", ObjectMatchingOptions());
  alone.Update(ids, slam, SameId);
  EXPECT_TRUE(alone.match().ambiguous);
  EXPECT_TRUE(alone.SurveyOfObject(SameId).empty());

  GnssEvidence gnss;
  const Sim3d slam_from_enu = TrueEnuFromSlam().Inverse();
  for (int k = 0; k < 40; ++k) {
    const double a = 0.05 * k;  // 2 rad of a 7 m orbit at 13.5 m
    const Eigen::Vector3d camera(7.0 * std::cos(a), 7.0 * std::sin(a), 13.5);
    GnssFix fix;
    fix.t_ns = SecondsToNs(0.25 * k);
    fix.enu_m = camera + Eigen::Vector3d(4.0, 0.0, 0.0);
    fix.accuracy_horizontal_m = 2.5;
    fix.accuracy_vertical_m = 5.0;
    gnss.fixes.push_back(fix);
    gnss.camera_world.push_back({fix.t_ns, slam_from_enu * camera});
  }
  SurveyAssociation helped(survey, "insulator", ObjectMatchingOptions());
  helped.Update(ids, slam, SameId, &gnss);
  ASSERT_TRUE(helped.match().ok()) << helped.match().reason;
  EXPECT_EQ(helped.SurveyOfObject(SameId),
            (std::map<int, int>{{11, 0}, {12, 1}, {13, 2}}));

  // While the track still fits the fixes, the choice holds.
  EXPECT_FALSE(helped.Update(ids, slam, SameId, &gnss));
  EXPECT_TRUE(helped.match().ok()) << helped.match().reason;
  EXPECT_EQ(helped.withdrawals(), 0);

  // The map breaks: its later keyframes land 6 m off a track that fits the
  // fixes. The fixes no longer back the choice, which is withdrawn.
  GnssEvidence broken = gnss;
  for (size_t k = 20; k < broken.camera_world.size(); ++k) {
    StampedPoint& c = broken.camera_world[k];
    c.p = slam_from_enu * (TrueEnuFromSlam() * c.p + Eigen::Vector3d(0.0, 6.0, 0.0));
  }
  EXPECT_TRUE(helped.Update(ids, slam, SameId, &broken));
  EXPECT_FALSE(helped.match().ok());
  EXPECT_TRUE(helped.SurveyOfObject(SameId).empty());
  EXPECT_EQ(helped.withdrawals(), 1);
  EXPECT_NE(helped.last_withdrawal().find("m RMS from"), std::string::npos)
      << helped.last_withdrawal();
  EXPECT_NE(helped.match().reason.find("withdrawn"), std::string::npos);
  // Once the track fits again, the fixes choose again.
  EXPECT_FALSE(helped.Update(ids, slam, SameId, &gnss));
  EXPECT_TRUE(helped.match().ok()) << helped.match().reason;

  // Disabled, the fixes are not used.
  GnssPriorOptions off;
  off.enabled = false;
  SurveyAssociation disabled(survey, "insulator", ObjectMatchingOptions(), off);
  disabled.Update(ids, slam, SameId, &gnss);
  EXPECT_TRUE(disabled.match().ambiguous);
}

// An association the positions made is not the fixes' to withdraw.
TEST(SurveyAssociation, GnssDoesNotWithdrawWhatThePositionsChose) {
  SurveyAssociation association(MiniatureSurvey(), "insulator", ObjectMatchingOptions());
  const Objects objects;
  association.Update(objects.ids, objects.slam, SameId);
  ASSERT_TRUE(association.match().ok()) << association.match().reason;
  // Fixes far off every track, and objects that fit nothing: the held
  // association stays.
  GnssEvidence elsewhere;
  for (int k = 0; k < 40; ++k) {
    GnssFix fix;
    fix.t_ns = SecondsToNs(0.25 * k);
    fix.enu_m = Eigen::Vector3d(3.0 * k, 0.0, 0.0);
    fix.accuracy_horizontal_m = 2.5;
    fix.accuracy_vertical_m = 5.0;
    elsewhere.fixes.push_back(fix);
    elsewhere.camera_world.push_back({fix.t_ns, Eigen::Vector3d(0.0, 0.1 * k, 0.0)});
  }
  const Points scattered = {{0, 0, 0}, {5, 1, 0}, {1, 9, 3}, {-4, 2, 7}};
  EXPECT_FALSE(association.Update({21, 22, 23, 24}, scattered, SameId, &elsewhere));
  EXPECT_TRUE(association.match().ok());
  EXPECT_EQ(association.withdrawals(), 0);
}

}  // namespace
}  // namespace ptisim::slam
