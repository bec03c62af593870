#include "slam/geo/gnss_prior.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "slam/geo/object_matching.h"
#include "tests/slam/geo/survey_layouts.h"

namespace ptisim::slam {
namespace {

using testing::Points;
using testing::ToSlam;
using testing::TrueEnuFromSlam;
using testing::TTower35kv;

// A civilian receiver's fix: it reports 2.5 m horizontal, 5 m vertical.
GnssFix Fix(double t_s, const Eigen::Vector3d& enu_m) {
  GnssFix fix;
  fix.t_ns = SecondsToNs(t_s);
  fix.enu_m = enu_m;
  fix.accuracy_horizontal_m = 2.5;
  fix.accuracy_vertical_m = 5.0;
  return fix;
}

// MatchObjects' inlier gate: what the positions cannot tell apart.
const double kTolerance = ObjectMatchingOptions().inlier_m;

// The camera on the T-tower orbit of issue 24 (radius 7 m at 13.5 m), ENU.
Eigen::Vector3d Orbit(double t_s) {
  const double a = 0.2 * t_s;  // rad/s: a turn in about 31 s
  return {7.0 * std::cos(a), 7.0 * std::sin(a), 13.5};
}

// Keyframes every 0.3 s over `duration_s`, in the SLAM frame of `enu_from_slam`;
// fixes at 5 Hz of the antenna 0.15 m above the camera at `camera_enu(t)`,
// with a civilian receiver's constant offset (2.1 sigma of what it reports)
// and 5 cm of white noise.
template <typename Track>
GnssEvidence Evidence(const Sim3d& enu_from_slam, double duration_s, Track camera_enu,
                      uint64_t seed = 1,
                      const Eigen::Vector3d& offset = Eigen::Vector3d(3.1, -4.2, 5.0)) {
  GnssEvidence e;
  const Sim3d slam_from_enu = enu_from_slam.Inverse();
  for (double t = 0.05; t <= duration_s; t += 0.3)
    e.camera_world.push_back({SecondsToNs(t), slam_from_enu * Orbit(t)});
  Rng rng(seed);
  for (int k = 0; k * 0.2 <= duration_s; ++k) {
    const Eigen::Vector3d noise(rng.Normal(0, 0.05), rng.Normal(0, 0.05),
                                rng.Normal(0, 0.05));
    e.fixes.push_back(
        Fix(k * 0.2, camera_enu(k * 0.2) + Eigen::Vector3d(0, 0, 0.15) + offset + noise));
  }
  return e;
}

// The T-tower's three strings in the SLAM frame (slam index k = survey k),
// as MatchObjects sees them: ambiguous, with the turned assignment a rival.
ObjectMatch AmbiguousTTower() {
  const Points tower = TTower35kv();
  ObjectMatch m = MatchObjects(ToSlam(tower, {0, 1, 2}, TrueEnuFromSlam(), 0.01, 3),
                               tower, ObjectMatchingOptions());
  return m;
}

bool IsIdentity(const std::vector<std::pair<int, int>>& pairs) {
  for (const auto& [s, e] : pairs)
    if (s != e) return false;
  return pairs.size() == 3;
}

TEST(GnssPrior, TheTTowerIsAmbiguousFromThePositionsAlone) {
  const ObjectMatch m = AmbiguousTTower();
  EXPECT_TRUE(m.ambiguous);
  ASSERT_FALSE(m.rivals.empty()) << m.reason;
  // One of the two is right, and they put the camera metres apart.
  const bool best_right = IsIdentity(m.pairs);
  EXPECT_NE(best_right, IsIdentity(m.rivals[0].pairs));
  const Eigen::Vector3d c = TrueEnuFromSlam().Inverse() * Orbit(0.0);
  EXPECT_GT((m.enu_from_slam * c - m.rivals[0].enu_from_slam * c).norm(), 5.0);
}

TEST(GnssPrior, CivilianFixesChooseTheRightAssignmentEitherWay) {
  // The fixes of the true track choose the identity assignment, whichever of
  // the two the positions ranked first.
  ObjectMatch m = AmbiguousTTower();
  const GnssEvidence evidence = Evidence(TrueEnuFromSlam(), 10.0, Orbit);
  ASSERT_TRUE(ResolveWithGnss(&m, evidence, TTower35kv(), kTolerance, GnssPriorOptions()))
      << m.reason;
  EXPECT_TRUE(m.ok());
  EXPECT_TRUE(IsIdentity(m.pairs));
  EXPECT_FALSE(m.chosen_by.empty());
  EXPECT_EQ(m.rivals.size(), AmbiguousTTower().rivals.size());
  std::printf("%s\n", m.chosen_by.c_str());

  // Fixes of the track the rival implies (the camera turned with the
  // strings about their axis of symmetry) choose the rival: the choice
  // follows the fixes, not the ranking.
  ObjectMatch turned = AmbiguousTTower();
  const Sim3d rival = turned.rivals[0].enu_from_slam;
  const Sim3d slam_from_enu = TrueEnuFromSlam().Inverse();
  const GnssEvidence other = Evidence(TrueEnuFromSlam(), 10.0, [&](double t) {
    return Eigen::Vector3d(rival * (slam_from_enu * Orbit(t)));
  });
  ASSERT_TRUE(
      ResolveWithGnss(&turned, other, TTower35kv(), kTolerance, GnssPriorOptions()))
      << turned.reason;
  EXPECT_EQ(turned.pairs, AmbiguousTTower().rivals[0].pairs);
}

TEST(GnssPrior, TheChosenTransformIsTheObjectsFitNotTheFixes) {
  ObjectMatch m = AmbiguousTTower();
  const std::vector<ObjectHypothesis> all = [&] {
    std::vector<ObjectHypothesis> h = {m};
    h.insert(h.end(), m.rivals.begin(), m.rivals.end());
    return h;
  }();
  ASSERT_TRUE(ResolveWithGnss(&m, Evidence(TrueEnuFromSlam(), 10.0, Orbit), TTower35kv(),
                              kTolerance, {}));
  bool found = false;
  for (const ObjectHypothesis& h : all) {
    if (h.pairs != m.pairs) continue;
    found = true;
    EXPECT_EQ(h.enu_from_slam.translation, m.enu_from_slam.translation);
    EXPECT_EQ(h.enu_from_slam.scale, m.enu_from_slam.scale);
  }
  EXPECT_TRUE(found);
}

TEST(GnssPrior, LeavesTheMatchAmbiguousWhenTheFixesCannotTell) {
  const GnssPriorOptions options;
  // Too few camera positions with a fix: the first second of flight.
  ObjectMatch early = AmbiguousTTower();
  EXPECT_FALSE(ResolveWithGnss(&early, Evidence(TrueEnuFromSlam(), 1.0, Orbit),
                               TTower35kv(), kTolerance, options));
  EXPECT_TRUE(early.ambiguous);
  EXPECT_NE(early.reason.find("GNSS cannot choose yet"), std::string::npos)
      << early.reason;

  // Hovering over one point: offset removed, every hypothesis' track is a
  // point, so the fixes tell none apart.
  ObjectMatch hover = AmbiguousTTower();
  GnssEvidence still = Evidence(TrueEnuFromSlam(), 10.0, Orbit);
  for (StampedPoint& c : still.camera_world) c.p = still.camera_world.front().p;
  for (GnssFix& f : still.fixes) f.enu_m = still.fixes.front().enu_m;
  EXPECT_FALSE(ResolveWithGnss(&hover, still, TTower35kv(), kTolerance, options));
  EXPECT_TRUE(hover.ambiguous);
  EXPECT_NE(hover.reason.find("GNSS cannot choose"), std::string::npos) << hover.reason;

  // Fixes that fit no hypothesis (another flight): no choice either.
  ObjectMatch wrong = AmbiguousTTower();
  const GnssEvidence elsewhere = Evidence(TrueEnuFromSlam(), 10.0, [](double t) {
    return Eigen::Vector3d(3.0 * t, 0.0, 13.5);
  });
  EXPECT_FALSE(ResolveWithGnss(&wrong, elsewhere, TTower35kv(), kTolerance, options));
  EXPECT_TRUE(wrong.ambiguous);
}

TEST(GnssPrior, AMatchWithoutRivalsIsLeftAlone) {
  const Points tower = testing::MiniatureTower();
  ObjectMatch m =
      MatchObjects(ToSlam(tower, {0, 1, 2, 3, 4, 5, 6}, TrueEnuFromSlam(), 0.01, 4),
                   tower, ObjectMatchingOptions());
  ASSERT_TRUE(m.ok()) << m.reason;
  const std::vector<std::pair<int, int>> pairs = m.pairs;
  EXPECT_FALSE(ResolveWithGnss(&m, Evidence(TrueEnuFromSlam(), 10.0, Orbit), tower,
                               kTolerance, {}));
  EXPECT_TRUE(m.ok());
  EXPECT_EQ(m.pairs, pairs);
  EXPECT_TRUE(m.chosen_by.empty());
}

TEST(GnssPrior, OnlyASymmetryOfTheWholeSurveyIsLeftToTheFixes) {
  // The T-tower's turn maps its survey onto itself; the double circuit's
  // too. The miniature tower is symmetric only without its peak string:
  // while that string is unmapped the positions are ambiguous, but the
  // mapped peak string will decide, so the fixes are not asked.
  const ObjectMatch t = AmbiguousTTower();
  EXPECT_TRUE(IsSurveySymmetry(t.enu_from_slam, t.rivals[0].enu_from_slam, TTower35kv(),
                               kTolerance));
  EXPECT_TRUE(
      IsSurveySymmetry(t.enu_from_slam, t.enu_from_slam, TTower35kv(), kTolerance));
  const Points circuit = testing::DoubleCircuit();
  const ObjectMatch c =
      MatchObjects(ToSlam(circuit, {0, 1, 2, 3, 4, 5}, TrueEnuFromSlam(), 0.02, 1),
                   circuit, ObjectMatchingOptions());
  ASSERT_FALSE(c.rivals.empty()) << c.reason;
  EXPECT_TRUE(
      IsSurveySymmetry(c.enu_from_slam, c.rivals[0].enu_from_slam, circuit, kTolerance));

  const Points tower = testing::MiniatureTower();
  const std::vector<int> without_peak = {0, 1, 3, 4, 5, 6};
  ObjectMatch m = MatchObjects(ToSlam(tower, without_peak, TrueEnuFromSlam(), 0.02, 2),
                               tower, ObjectMatchingOptions());
  ASSERT_TRUE(m.ambiguous) << m.reason;
  ASSERT_FALSE(m.rivals.empty()) << m.reason;
  EXPECT_FALSE(
      IsSurveySymmetry(m.enu_from_slam, m.rivals[0].enu_from_slam, tower, kTolerance));
  EXPECT_FALSE(ResolveWithGnss(&m, Evidence(TrueEnuFromSlam(), 10.0, Orbit), tower,
                               kTolerance, {}));
  EXPECT_TRUE(m.ambiguous);
  EXPECT_NE(m.reason.find("no symmetry of the survey"), std::string::npos) << m.reason;

  // Without the peak string in the survey either, the turn is a symmetry.
  Points no_peak_survey;
  for (int k : without_peak) no_peak_survey.push_back(tower[k]);
  ObjectMatch n = MatchObjects(ToSlam(tower, without_peak, TrueEnuFromSlam(), 0.02, 2),
                               no_peak_survey, ObjectMatchingOptions());
  ASSERT_FALSE(n.rivals.empty()) << n.reason;
  EXPECT_TRUE(IsSurveySymmetry(n.enu_from_slam, n.rivals[0].enu_from_slam, no_peak_survey,
                               kTolerance));
}

TEST(GnssPrior, FitTrackRemovesTheOffsetAndInterpolates) {
  // A straight line at constant speed: fixes at 5 Hz interpolate exactly
  // onto keyframes between them; a constant offset costs nothing.
  const Sim3d identity;
  GnssEvidence e;
  const auto line = [](double t) { return Eigen::Vector3d(1.5 * t, -0.5 * t, 2.0); };
  for (int k = 0; k <= 50; ++k)
    e.fixes.push_back(Fix(0.2 * k, line(0.2 * k) + Eigen::Vector3d(4, 5, 6)));
  for (double t = 0.07; t < 10.0; t += 0.31)
    e.camera_world.push_back({SecondsToNs(t), line(t)});
  const GnssPriorOptions options;
  const TrackFit fit = FitTrack(identity, e, options);
  EXPECT_NEAR(fit.rms_m, 0.0, 1e-9);
  EXPECT_EQ(fit.used, static_cast<int>(e.camera_world.size()));
  EXPECT_LT((fit.offset_m - Eigen::Vector3d(4, 5, 6)).norm(), 1e-9);
  // Beyond the 0.5 m lever arm: (|(4, 5)| - 0.5) / 2.5 and (6 - 0.5) / 5.
  EXPECT_NEAR(fit.offset_sigmas, std::hypot((std::hypot(4.0, 5.0) - 0.5) / 2.5, 1.1),
              1e-9);
  EXPECT_EQ(Disagreement(fit, options), "");

  // A hole in the fixes longer than max_fix_gap_s: the positions in it do
  // not count.
  GnssEvidence holed = e;
  holed.fixes.erase(holed.fixes.begin() + 10, holed.fixes.begin() + 20);  // 2.0-3.8 s
  int outside = 0;
  for (const StampedPoint& c : e.camera_world)
    outside += NsToSeconds(c.t_ns) <= 1.8 || NsToSeconds(c.t_ns) >= 4.0;
  EXPECT_EQ(FitTrack(identity, holed, options).used, outside);

  // A track scaled by 1.1 about its start disagrees by about a tenth of its spread.
  const double spread =
      FitTrack(Sim3d(0.0, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()), e,
               options)
          .rms_m;
  const TrackFit scaled = FitTrack(
      Sim3d(1.1, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()), e, options);
  EXPECT_NEAR(scaled.rms_m, 0.1 * spread, 1e-6 * spread);
  EXPECT_EQ(Disagreement(scaled, options), "");  // 0.45 m: within max_rms_m
  const TrackFit half_again = FitTrack(
      Sim3d(1.5, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()), e, options);
  EXPECT_NE(Disagreement(half_again, options).find("m RMS from"), std::string::npos);

  // Fewer positions than min_fixes: no fit.
  GnssEvidence few = e;
  few.camera_world.resize(options.min_fixes - 1);
  EXPECT_EQ(FitTrack(identity, few, options).rms_m, -1.0);
}

TEST(GnssPrior, AnOffsetFarBeyondTheReportedAccuracyRulesTheTrackOut) {
  const Sim3d identity;
  GnssEvidence e;
  const auto line = [](double t) { return Eigen::Vector3d(1.5 * t, -0.5 * t, 2.0); };
  for (double t = 0.0; t < 10.0; t += 0.2) {
    e.fixes.push_back(Fix(t, line(t)));
    e.camera_world.push_back({SecondsToNs(t), line(t)});
  }
  const GnssPriorOptions options;
  // 4 sigma is 10.5 m horizontally (with the 0.5 m lever arm) or 20.5 m up.
  for (const auto& [offset, agrees] :
       std::vector<std::pair<Eigen::Vector3d, bool>>{{{10.3, 0.0, 0.0}, true},
                                                     {{10.7, 0.0, 0.0}, false},
                                                     {{0.0, 0.0, -20.3}, true},
                                                     {{0.0, 0.0, 20.7}, false},
                                                     {{0.3, 0.3, 0.4}, true}}) {
    GnssEvidence shifted = e;
    for (GnssFix& f : shifted.fixes) f.enu_m += offset;
    const TrackFit fit = FitTrack(identity, shifted, options);
    EXPECT_EQ(Disagreement(fit, options).empty(), agrees) << offset.transpose();
  }
  // A receiver that reports no error at all allows the lever arm, nothing more.
  GnssEvidence exact = e;
  for (GnssFix& f : exact.fixes) {
    f.accuracy_horizontal_m = f.accuracy_vertical_m = 0.0;
    f.enu_m.z() += 0.4;
  }
  EXPECT_EQ(Disagreement(FitTrack(identity, exact, options), options), "");
  for (GnssFix& f : exact.fixes) f.enu_m.z() += 0.2;
  EXPECT_TRUE(std::isinf(FitTrack(identity, exact, options).offset_sigmas));
}

TEST(GnssPrior, DoesNotChooseATrackMetresBeyondTheReceiversAccuracy) {
  // The right track's shape, but 25 m east of where the receiver says (10
  // sigma): a map that is wrong as a whole. Ambiguous it stays.
  ObjectMatch m = AmbiguousTTower();
  const GnssEvidence far =
      Evidence(TrueEnuFromSlam(), 10.0, Orbit, 1, Eigen::Vector3d(25.0, 0.0, 0.0));
  EXPECT_FALSE(ResolveWithGnss(&m, far, TTower35kv(), kTolerance, GnssPriorOptions()));
  EXPECT_TRUE(m.ambiguous);
  EXPECT_NE(m.reason.find("off the fixes"), std::string::npos) << m.reason;
}

TEST(GnssLog, GivesTheFixesUpToATime) {
  GnssLog log;
  EXPECT_TRUE(log.empty());
  for (int k = 0; k < 5; ++k) log.Add(Fix(0.2 * k, Eigen::Vector3d(k, 0, 0)));
  EXPECT_FALSE(log.empty());
  EXPECT_EQ(log.Until(SecondsToNs(0.4)).size(), 3u);  // 0, 0.2 and 0.4 s
  EXPECT_EQ(log.Until(SecondsToNs(0.39)).size(), 2u);
  EXPECT_EQ(log.Until(-1).size(), 0u);
  EXPECT_EQ(log.Until(SecondsToNs(9.0)).size(), 5u);
}

}  // namespace
}  // namespace ptisim::slam
