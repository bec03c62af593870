// The simulated GNSS receiver: the antenna's lever arm, WGS84 beside ENU, the
// rtk profile's centimetres and the civilian profile's shape (metres of
// offset that barely moves, as the paper's airborne GPS in Table 2), seeds.

#include "sim/sensors/gnss.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

const slam::EnuFrame kEnu({30.5284, 114.3566, 40.0});

// A camera circling at 1 m/s, 3 m from the origin, 1.7 m up.
MotionState Circle(double t) {
  MotionState s;
  s.t_s = t;
  s.world_from_cam.translation = {3.0 * std::cos(t / 3.0), 3.0 * std::sin(t / 3.0), 1.7};
  return s;
}

// Per-axis errors of every fix against the antenna's true position.
std::vector<Eigen::Vector3d> Errors(const std::vector<GnssFix>& fixes,
                                    const GnssOptions& o) {
  std::vector<Eigen::Vector3d> e;
  for (const GnssFix& f : fixes) {
    e.push_back(f.enu_m - AntennaPosition(Circle(slam::NsToSeconds(f.t_ns)), o));
  }
  return e;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(Gnss, AnErrorFreeReceiverReportsTheAntennaAboveTheCameraInBothFrames) {
  GnssOptions o;
  o.profile = GnssProfile::Named("rtk");
  o.profile.drift_sigma_m.setZero();
  o.profile.noise_sigma_m.setZero();
  const std::vector<GnssFix> fixes = SimulateGnss(Circle, 10.0, o, kEnu);
  ASSERT_EQ(fixes.size(), 51u);  // 0 ... 10 s at 5 Hz
  for (const GnssFix& f : fixes) {
    const MotionState s = Circle(slam::NsToSeconds(f.t_ns));
    EXPECT_NEAR(
        (f.enu_m - s.world_from_cam.translation - Eigen::Vector3d(0, 0, 0.15)).norm(),
        0.0, 1e-12);
    EXPECT_NEAR((kEnu.FromWgs84(f.wgs84) - f.enu_m).norm(), 0.0, 1e-6);
  }
  EXPECT_EQ(fixes[1].t_ns, 200'000'000);
}

TEST(Gnss, RtkIsCentimetreLevel) {
  GnssOptions o;
  o.profile = GnssProfile::Named("rtk");
  const std::vector<Eigen::Vector3d> e = Errors(SimulateGnss(Circle, 3600.0, o, kEnu), o);
  double h = 0, v = 0;
  for (const Eigen::Vector3d& x : e) {
    h += 0.5 * (x.x() * x.x() + x.y() * x.y());
    v += x.z() * x.z();
  }
  h = std::sqrt(h / e.size());
  v = std::sqrt(v / e.size());
  std::printf("  rtk: %.4f m per horizontal axis, %.4f m vertical (RMS)\n", h, v);
  EXPECT_NEAR(h, 0.018, 0.004);  // "about 2 cm horizontal"
  EXPECT_NEAR(v, 0.029, 0.006);  // "about 3 cm vertical"
}

// Over 50 one-minute flights: the raw error is metres, its spread within a
// flight is decimetres, and aligning the first fix leaves decimetres, as the
// paper's Table 2 has it (RMSE 7.79 m, S.D. 0.21 m, aligned 0.38 m).
TEST(Gnss, CivilianIsAnOffsetOfMetresThatBarelyMoves) {
  std::vector<double> rmse, spread, aligned_rmse;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    GnssOptions o;
    o.seed = seed;
    const std::vector<Eigen::Vector3d> e = Errors(SimulateGnss(Circle, 60.0, o, kEnu), o);
    double sum = 0, sum2 = 0, aligned = 0;
    for (const Eigen::Vector3d& x : e) {
      sum += x.norm();
      sum2 += x.squaredNorm();
      aligned += (x - e.front()).squaredNorm();
    }
    const double n = static_cast<double>(e.size());
    rmse.push_back(std::sqrt(sum2 / n));
    spread.push_back(std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))));
    aligned_rmse.push_back(std::sqrt(aligned / n));
  }
  std::printf(
      "  civilian medians over 50 flights: RMSE %.2f m, S.D. %.3f m, aligned %.3f m\n",
      Median(rmse), Median(spread), Median(aligned_rmse));
  EXPECT_GT(Median(rmse), 2.0);
  EXPECT_LT(Median(rmse), 15.0);  // "civilian GPS usually has an error of 2-15 m"
  EXPECT_GT(Median(spread), 0.05);
  EXPECT_LT(Median(spread), 0.5);
  EXPECT_GT(Median(aligned_rmse), 0.1);
  EXPECT_LT(Median(aligned_rmse), 0.8);
}

TEST(Gnss, SeedsRepeatAndDifferAndNoneGivesNothing) {
  GnssOptions a, b;
  b.seed = 2;
  EXPECT_EQ(slam::GnssCsv(SimulateGnss(Circle, 5.0, a, kEnu)),
            slam::GnssCsv(SimulateGnss(Circle, 5.0, a, kEnu)));
  EXPECT_NE(slam::GnssCsv(SimulateGnss(Circle, 5.0, a, kEnu)),
            slam::GnssCsv(SimulateGnss(Circle, 5.0, b, kEnu)));
  GnssOptions none;
  none.profile = GnssProfile::Named("none");
  EXPECT_TRUE(SimulateGnss(Circle, 5.0, none, kEnu).empty());
  EXPECT_THROW(GnssProfile::Named("gps"), slam::InputError);
}

}  // namespace
}  // namespace ptisim::sim
