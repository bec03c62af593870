#include "sim/lighting/exposure_controller.h"

#include <cmath>

#include <gtest/gtest.h>

#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

ExposureController::Options Auto(double tau_s) {
  ExposureController::Options o;
  o.mode = ExposureController::Mode::kAuto;
  o.adaptation_s = tau_s;
  return o;
}

TEST(ExposureController, FixedStaysFixed) {
  ExposureController::Options o;
  o.mode = ExposureController::Mode::kFixed;
  o.gain = 2.5;
  ExposureController c(o);
  for (int i = 0; i < 100; ++i) {
    const double metered = (i % 7 == 0) ? 100.0 : 0.01 * (i + 1);
    EXPECT_DOUBLE_EQ(c.Update(i / 30.0, metered), 2.5);
  }
  EXPECT_DOUBLE_EQ(c.gain(), 2.5);
}

TEST(ExposureController, StepResponseReaches63PercentAtTau) {
  // The meter steps by a factor e (one log unit) right after t = 0: the log
  // gain must cover 1 - 1/e of the step at t = tau, whatever the frame rate.
  const double tau = 0.5;
  for (double fps : {30.0, 25.0, 60.0}) {
    ExposureController c(Auto(tau));
    EXPECT_DOUBLE_EQ(c.Update(0.0, 1.0), 1.0);  // first frame: settled on the meter
    const int frames = static_cast<int>(std::lround(2.0 * tau * fps));
    for (int i = 1; i <= frames; ++i) {
      const double t = i / fps;
      const double g = c.Update(t, std::exp(1.0));
      EXPECT_NEAR(std::log(g), 1.0 - std::exp(-t / tau), 1e-9) << "fps " << fps;
      if (std::abs(t - tau) < 1e-9) {
        EXPECT_NEAR(std::log(g), 0.632, 1e-3);
      }
    }
  }
}

TEST(ExposureController, BrightnessPumpsAfterALightDrop) {
  // The scene becomes 4x darker at 1 s: for a while the frame stays under-
  // exposed (gain below the meter), then recovers.
  ExposureController c(Auto(0.4));
  double gain_after_drop = 0.0, gain_late = 0.0;
  for (int i = 0; i <= 90; ++i) {
    const double t = i / 30.0;
    const double metered = t <= 1.0 ? 1.0 : 4.0;
    const double g = c.Update(t, metered);
    if (i == 31) gain_after_drop = g;
    if (i == 90) gain_late = g;
  }
  EXPECT_LT(gain_after_drop, 1.5);
  EXPECT_NEAR(gain_late, 4.0, 0.05);
}

TEST(ExposureController, InitialGainLimitsAndCompensation) {
  ExposureController::Options o = Auto(1.0);
  o.initial_gain = 0.5;
  o.min_gain = 0.25;
  o.max_gain = 8.0;
  o.compensation_stops = 1.0;
  ExposureController c(o);
  EXPECT_DOUBLE_EQ(c.gain(), 0.5);
  EXPECT_DOUBLE_EQ(c.Update(0.0, 2.0), 0.5);  // no time has passed yet
  for (int i = 1; i <= 600; ++i) c.Update(i / 30.0, 2.0);
  EXPECT_NEAR(c.gain(), 4.0, 1e-6);  // +1 stop over the meter
  for (int i = 601; i <= 1200; ++i) c.Update(i / 30.0, 100.0);
  EXPECT_DOUBLE_EQ(c.gain(), 8.0);  // clamped at max_gain
  c.Reset();
  EXPECT_DOUBLE_EQ(c.gain(), 0.5);
}

TEST(ExposureController, ZeroAdaptationFollowsInstantly) {
  ExposureController c(Auto(0.0));
  c.Update(0.0, 1.0);
  EXPECT_DOUBLE_EQ(c.Update(1.0 / 30, 3.0), 3.0);
  EXPECT_DOUBLE_EQ(c.Update(1.0 / 30, 0.2), 0.2);  // same time stamp: still instant
}

TEST(ExposureController, IsDeterministic) {
  ExposureController a(Auto(0.3)), b(Auto(0.3));
  for (int i = 0; i < 200; ++i) {
    const double metered = 1.0 + 0.5 * std::sin(0.37 * i) + (i > 100 ? 2.0 : 0.0);
    EXPECT_EQ(a.Update(i / 30.0, metered), b.Update(i / 30.0, metered));
  }
}

TEST(ExposureController, BadOptionsThrowNamingTheField) {
  ExposureController::Options o;
  o.min_gain = 2.0;
  o.max_gain = 1.0;
  try {
    ExposureController c(o);
    FAIL() << "no InputError";
  } catch (const slam::InputError& e) {
    EXPECT_EQ(e.where().field, "exposure.max_gain");
  }
  o = ExposureController::Options();
  o.adaptation_s = -1.0;
  EXPECT_FALSE(o.Check());
  EXPECT_THROW(ExposureController{o}, slam::InputError);
}

}  // namespace
}  // namespace ptisim::sim
