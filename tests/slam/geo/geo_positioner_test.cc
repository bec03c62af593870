#include "slam/geo/geo_positioner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "slam/core/random.h"
#include "slam/geo/object_matching.h"

namespace ptisim::slam {
namespace {

const Wgs84 kOrigin{30.5284, 114.3566, 42.0};

// The miniature_t_tower's seven insulator strings, surveyed (ENU m).
Survey MiniatureSurvey() {
  const std::vector<Eigen::Vector3d> enu = {
      {-0.93519, -0.01558, 1.54340}, {0.94870, -0.00553, 1.53601},
      {-0.02223, -0.54268, 1.87681}, {-1.59054, -0.25262, 1.15518},
      {-1.61264, 0.26499, 1.01543},  {1.59887, -0.25821, 0.98139},
      {1.59756, 0.26603, 1.16438}};
  const EnuFrame frame(kOrigin);
  Survey survey;
  survey.origin = kOrigin;
  for (size_t i = 0; i < enu.size(); ++i) {
    SurveyedObject o;
    o.instance = static_cast<int>(i);
    o.name = "insulator_" + std::to_string(i);
    o.class_name = "insulator";
    o.enu_m = enu[i];
    o.sigma_m = 0.02;
    o.wgs84 = frame.ToWgs84(enu[i]);
    survey.objects.push_back(o);
  }
  return survey;
}

// Batches of a UAV flying about the tower, mapped by a monocular SLAM whose
// world is `enu_from_slam`^-1 of ENU.
struct Flight {
  Survey survey = MiniatureSurvey();
  Sim3d enu_from_slam{0.37,
                      Eigen::Quaterniond(Eigen::AngleAxisd(
                          -1.2, Eigen::Vector3d(0.6, 0.2, -0.7).normalized())),
                      Eigen::Vector3d(-3.0, 8.0, 2.5)};

  // ENU pose of a camera at `eye` looking at the tower.
  static Rigid3d EnuPose(const Eigen::Vector3d& eye) {
    return LookAt(eye, Eigen::Vector3d(0.0, 0.0, 1.4));
  }
  // The SLAM pose world_from_cam of that camera.
  Rigid3d SlamPose(const Eigen::Vector3d& eye) const {
    const Rigid3d enu_from_cam = EnuPose(eye);
    return Rigid3d(enu_from_slam.rotation.conjugate() * enu_from_cam.rotation,
                   enu_from_slam.Inverse() * eye);
  }
  // One batch from `eye`: the objects in `visible`, each batch estimate off
  // by `noise_m` per axis (ENU metres) and the fused estimate by `fused_m`.
  GeoObservation Batch(double t_s, const Eigen::Vector3d& eye,
                       const std::vector<int>& visible, double noise_m, Rng& rng,
                       double fused_m = 0.005) const {
    GeoObservation obs;
    obs.t_s = t_s;
    obs.world_from_reference = SlamPose(eye);
    const Sim3d slam_from_enu = enu_from_slam.Inverse();
    for (int index : visible) {
      const Eigen::Vector3d p = survey.objects[index].enu_m;
      GeoObjectObservation o;
      o.survey_index = index;
      o.slam_batch = slam_from_enu * (p + Noise(noise_m, rng));
      o.slam_fused = slam_from_enu * (p + Noise(fused_m, rng));
      obs.objects.push_back(o);
    }
    return obs;
  }
  static Eigen::Vector3d Noise(double sigma_m, Rng& rng) {
    return Eigen::Vector3d(rng.Normal(0, sigma_m), rng.Normal(0, sigma_m),
                           rng.Normal(0, sigma_m));
  }
  // Orbit of radius 4 m at 1.6 m height, angle in degrees.
  static Eigen::Vector3d Orbit(double angle_deg) {
    const double a = angle_deg * M_PI / 180.0;
    return Eigen::Vector3d(4.0 * std::cos(a), 4.0 * std::sin(a), 1.6);
  }
  // Position error (m) of the positioner's ENU pose of a camera at `eye`.
  double PositionError(const GeoPositioner& geo, const Eigen::Vector3d& eye) const {
    return (geo.EnuFromSlamPose(SlamPose(eye))->translation - eye).norm();
  }
  double RotationErrorDeg(const GeoPositioner& geo, const Eigen::Vector3d& eye) const {
    return geo.EnuFromSlamPose(SlamPose(eye))
               ->rotation.angularDistance(EnuPose(eye).rotation) *
           180.0 / M_PI;
  }
};

const std::vector<int> kAll = {0, 1, 2, 3, 4, 5, 6};

// UAV position errors (m) over 24 batches of a 180-degree orbit, all seven
// strings in view with `noise_m` per axis, for seeds 1..`seeds`.
struct OrbitErrors {
  double mean_before_m = 0, max_before_m = 0;  // batches 1-11: per-batch fit
  double mean_after_m = 0, max_after_m = 0;    // batches 12-24: refit (or fallback)
  double max_rotation_after_deg = 0, max_scale_error = 0;
  int refined = 0, after = 0;  // batches refined / after the 12th
};

OrbitErrors FlyOrbits(GeoPositioner::Options::RefitFrom refit_from, double noise_m,
                      int seeds) {
  const Flight flight;
  GeoPositioner::Options options;
  options.refit_from = refit_from;
  OrbitErrors out;
  int before = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    GeoPositioner geo(options, flight.survey);
    Rng rng(seed);
    for (int b = 0; b < 24; ++b) {
      const Eigen::Vector3d eye = Flight::Orbit(b * 7.5);
      EXPECT_TRUE(geo.AddObservation(flight.Batch(b, eye, kAll, noise_m, rng)));
      EXPECT_EQ(geo.continuous_observations(), b + 1);
      const double e = flight.PositionError(geo, eye);
      if (b + 1 < 12) {
        EXPECT_FALSE(geo.refined());
        out.mean_before_m += e;
        out.max_before_m = std::max(out.max_before_m, e);
        ++before;
      } else {
        EXPECT_EQ(geo.refit_times_s().size(), geo.refined() ? 5u : 1u);
        out.mean_after_m += e;
        out.max_after_m = std::max(out.max_after_m, e);
        out.max_rotation_after_deg =
            std::max(out.max_rotation_after_deg, flight.RotationErrorDeg(geo, eye));
        out.max_scale_error = std::max(
            out.max_scale_error,
            std::abs(geo.enu_from_slam()->scale / flight.enu_from_slam.scale - 1.0));
        out.refined += geo.refined();
        ++out.after;
      }
    }
  }
  out.mean_before_m /= before;
  out.mean_after_m /= out.after;
  return out;
}

TEST(GeoPositioner, RecoversKnownSim3FromNoisyObjects) {
  {
    const Flight flight;
    GeoPositioner geo(GeoPositioner::Options(), flight.survey);
    EXPECT_FALSE(geo.enu_from_slam().has_value());
    EXPECT_FALSE(geo.EnuFromSlamPose(Rigid3d()).has_value());
  }
  using RefitFrom = GeoPositioner::Options::RefitFrom;
  const OrbitErrors paper = FlyOrbits(RefitFrom::kUavPositions, 0.03, 20);
  const OrbitErrors objects = FlyOrbits(RefitFrom::kObjects, 0.03, 20);
  std::printf("objects 3 cm, 4 m orbit, 20 seeds: per-batch fit mean %.3f max %.3f m\n",
              paper.mean_before_m, paper.max_before_m);
  std::printf(
      "  refit on UAV positions (paper): mean %.3f max %.3f m, rotation max %.2f deg,"
      " scale max %.2f%%, refined %d of %d\n",
      paper.mean_after_m, paper.max_after_m, paper.max_rotation_after_deg,
      100 * paper.max_scale_error, paper.refined, paper.after);
  std::printf(
      "  refit on objects:               mean %.3f max %.3f m, rotation max %.2f deg,"
      " scale max %.2f%%\n",
      objects.mean_after_m, objects.max_after_m, objects.max_rotation_after_deg,
      100 * objects.max_scale_error);
  // Per-batch: 3 cm on seven strings about 1.5 m apart, seen from 4 m.
  EXPECT_LT(paper.mean_before_m, 0.12);
  EXPECT_LT(paper.max_before_m, 0.35);
  // The paper's refit (with the degenerate-spread fallback) is no better on
  // average here, and its weak rotation shows in the worst case.
  EXPECT_LT(paper.mean_after_m, 0.10);
  EXPECT_LT(paper.max_after_m, 0.40);
  EXPECT_GT(paper.refined, 0);
  EXPECT_LT(paper.max_scale_error, 0.05);
  // Five batches of seven objects: about sqrt(35 / 7) better than one.
  EXPECT_EQ(objects.refined, objects.after);
  EXPECT_LT(objects.mean_after_m, 0.04);
  EXPECT_LT(objects.max_after_m, 0.10);
  EXPECT_LT(objects.max_rotation_after_deg, 2.5);
  EXPECT_LT(objects.max_scale_error, 0.02);
}

TEST(GeoPositioner, WithFewerThanThreeObjectsTheLastTransformCarriesOn) {
  const Flight flight;
  GeoPositioner geo(GeoPositioner::Options(), flight.survey);
  Rng rng(5);
  // Not initialised by a batch with two objects.
  EXPECT_FALSE(geo.AddObservation(flight.Batch(0, Flight::Orbit(0), {0, 1}, 0.02, rng)));
  EXPECT_FALSE(geo.enu_from_slam().has_value());
  for (int b = 1; b <= 4; ++b)
    EXPECT_TRUE(
        geo.AddObservation(flight.Batch(b, Flight::Orbit(10 * b), kAll, 0.02, rng)));
  EXPECT_EQ(geo.continuous_observations(), 4);
  const Sim3d before = *geo.enu_from_slam();
  // Two objects, then none: the count resets, the transform stays.
  EXPECT_FALSE(geo.AddObservation(flight.Batch(5, Flight::Orbit(50), {3, 4}, 0.02, rng)));
  EXPECT_EQ(geo.continuous_observations(), 0);
  EXPECT_FALSE(geo.AddObservation(flight.Batch(6, Flight::Orbit(60), {}, 0.02, rng)));
  const Sim3d after = *geo.enu_from_slam();
  EXPECT_EQ(after.scale, before.scale);
  EXPECT_EQ(after.translation, before.translation);
  EXPECT_EQ(after.rotation.coeffs(), before.rotation.coeffs());
  // The current frame still gets an ENU pose (lines 14-15).
  EXPECT_LT(flight.PositionError(geo, Flight::Orbit(70)), 0.3);
  // Three strings hanging in a line (here: made collinear) are no better.
  Flight line = flight;
  line.survey.objects[1].enu_m = {0.0, 0.0, 1.0};
  line.survey.objects[2].enu_m = {0.0, 0.0, 2.0};
  line.survey.objects[3].enu_m = {0.0, 0.0, 3.0};
  GeoPositioner collinear(GeoPositioner::Options(), line.survey);
  EXPECT_FALSE(
      collinear.AddObservation(line.Batch(0, Flight::Orbit(0), {1, 2, 3}, 0.0, rng)));
  EXPECT_EQ(collinear.continuous_observations(), 0);
}

TEST(GeoPositioner, RefitUsesTheFiveLowestDeviationObservations) {
  const Flight flight;
  GeoPositioner geo(GeoPositioner::Options(), flight.survey);
  Rng rng(8);
  // Twelve batches over 165 degrees: five nearly exact ones, six with 4 cm
  // noise, and at t = 7 s one whose objects are all 0.6 m off (a wrong
  // depth): its UAV position is off by metres.
  const std::vector<double> exact = {1, 3, 6, 9, 11};
  for (int b = 0; b < 12; ++b) {
    const bool is_exact = std::count(exact.begin(), exact.end(), b) > 0;
    GeoObservation obs =
        flight.Batch(b, Flight::Orbit(15 * b), kAll, is_exact ? 0.002 : 0.04, rng);
    if (b == 7)
      for (GeoObjectObservation& o : obs.objects)
        o.slam_batch =
            flight.enu_from_slam.Inverse() *
            (flight.enu_from_slam * o.slam_batch * 1.4 + Eigen::Vector3d(0.6, 0, 0));
    EXPECT_TRUE(geo.AddObservation(obs));
  }
  ASSERT_TRUE(geo.refined());
  std::vector<double> used = geo.refit_times_s();
  std::sort(used.begin(), used.end());
  EXPECT_EQ(used, exact);
  double worst_m = 0.0;
  for (int b = 0; b < 12; ++b)
    worst_m = std::max(worst_m, flight.PositionError(geo, Flight::Orbit(15 * b)));
  std::printf("refit on the five best of twelve (one 0.6 m bad): max UAV error %.4f m\n",
              worst_m);
  EXPECT_LT(worst_m, 0.02);
}

TEST(GeoPositioner, RefinedTransformStaysThroughAShortRun) {
  // Refined after 12 batches; a batch with two objects ends the run; the
  // next run keeps R_gol (AddObservation: false) until its own 12th batch.
  const Flight flight;
  GeoPositioner geo(GeoPositioner::Options(), flight.survey);
  Rng rng(3);
  for (int b = 0; b < 12; ++b)
    geo.AddObservation(flight.Batch(b, Flight::Orbit(15 * b), kAll, 0.01, rng));
  ASSERT_TRUE(geo.refined());
  const Eigen::Matrix4d refined = geo.enu_from_slam()->ToMatrix();
  EXPECT_FALSE(
      geo.AddObservation(flight.Batch(12, Flight::Orbit(180), {0, 1}, 0.01, rng)));
  for (int b = 13; b < 24; ++b) {
    EXPECT_FALSE(
        geo.AddObservation(flight.Batch(b, Flight::Orbit(15 * b), kAll, 0.01, rng)));
    EXPECT_TRUE(geo.refined());
    EXPECT_EQ(geo.enu_from_slam()->ToMatrix(), refined);
  }
  EXPECT_EQ(geo.continuous_observations(), 11);
  EXPECT_TRUE(geo.AddObservation(flight.Batch(24, Flight::Orbit(360), kAll, 0.01, rng)));
  EXPECT_NE(geo.enu_from_slam()->ToMatrix(), refined);
  for (double t : geo.refit_times_s()) EXPECT_GE(t, 13.0);  // only the new run
}

TEST(GeoPositioner, HoveringFallsBackToTheBestBatchFit) {
  // Twelve batches from one spot: the UAV positions cannot fix a rotation,
  // so the lowest-deviation batch's own object fit is used.
  const Flight flight;
  GeoPositioner geo(GeoPositioner::Options(), flight.survey);
  Rng rng(13);
  const Eigen::Vector3d hover = Flight::Orbit(30);
  GeoObservation best;
  for (int b = 0; b < 12; ++b) {
    const GeoObservation obs = flight.Batch(b, hover, kAll, b == 4 ? 0.003 : 0.03, rng);
    if (b == 4) best = obs;
    EXPECT_TRUE(geo.AddObservation(obs));
  }
  EXPECT_EQ(geo.continuous_observations(), 12);
  EXPECT_FALSE(geo.refined());
  ASSERT_EQ(geo.refit_times_s().size(), 1u);
  EXPECT_EQ(geo.refit_times_s()[0], 4.0);
  std::vector<Eigen::Vector3d> from, to;
  for (const GeoObjectObservation& o : best.objects) {
    from.push_back(o.slam_batch);
    to.push_back(flight.survey.objects[o.survey_index].enu_m);
  }
  const Sim3d expected = FitSim3(from, to);
  EXPECT_NEAR((geo.enu_from_slam()->ToMatrix() - expected.ToMatrix()).norm(), 0.0, 1e-12);
  const double error_m = flight.PositionError(geo, hover);
  std::printf("hover fallback: UAV error %.4f m\n", error_m);
  EXPECT_LT(error_m, 0.03);
}

TEST(GeoPositioner, Wgs84OfASurveyedPointRoundTrips) {
  // Write the survey as PTI-Sim does, read it back, and send a camera to
  // each surveyed object: its WGS84 is the file's.
  const Survey truth = MiniatureSurvey();
  std::string text = std::string(kSurveyCsvHeader) + "\n";
  for (const SurveyedObject& o : truth.objects) {
    char line[256];
    std::snprintf(line, sizeof(line), "%d,%s,%s,%.5f,%.5f,%.5f,%.4f,%.9f,%.9f,%.4f\n",
                  o.instance, o.name.c_str(), o.class_name.c_str(), o.enu_m.x(),
                  o.enu_m.y(), o.enu_m.z(), o.sigma_m, o.wgs84.latitude_deg,
                  o.wgs84.longitude_deg, o.wgs84.altitude_m);
    text += line;
  }
  Flight flight;
  flight.survey = ParseSurvey(text, "survey.csv");
  GeoPositioner geo(GeoPositioner::Options(), flight.survey);
  Rng rng(1);
  ASSERT_TRUE(geo.AddObservation(flight.Batch(0, Flight::Orbit(0), kAll, 0.0, rng, 0.0)));
  const EnuFrame frame(kOrigin);
  double worst_m = 0.0;
  for (const SurveyedObject& o : flight.survey.objects) {
    const std::optional<Rigid3d> enu_from_cam =
        geo.EnuFromSlamPose(flight.SlamPose(o.enu_m));
    ASSERT_TRUE(enu_from_cam.has_value());
    const std::optional<Wgs84> g = geo.ToWgs84(enu_from_cam->translation);
    ASSERT_TRUE(g.has_value());
    // Compare in metres, in the true frame.
    worst_m = std::max(worst_m, (frame.FromWgs84(*g) - frame.FromWgs84(o.wgs84)).norm());
  }
  std::printf("WGS84 round trip: worst %.2e m\n", worst_m);
  EXPECT_LT(worst_m, 5e-4);
  EXPECT_FALSE(GeoPositioner(GeoPositioner::Options(), Survey()).ToWgs84({0, 0, 0}));
}

TEST(GeoPositionerOptions, CheckRejectsInconsistentCounts) {
  GeoPositioner::Options options;
  EXPECT_TRUE(options.Check());
  options.refit_best = 13;  // more than the 12 it chooses from
  EXPECT_FALSE(options.Check());
  options = GeoPositioner::Options();
  options.min_objects = 2;
  EXPECT_FALSE(options.Check());
}

}  // namespace
}  // namespace ptisim::slam
