#include "sim/render/sensor.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

// Options with every effect off; tests switch on the one they look at.
Sensor::Options PlainOptions() {
  Sensor::Options o;
  o.noise = false;
  o.vignetting = 0.0;
  o.bloom_strength = 0.0;
  o.streak_strength = 0.0;
  return o;
}

cv::Mat Uniform(int width, int height, float value) {
  return cv::Mat(height, width, CV_32FC3, cv::Scalar(value, value, value));
}

// A smooth colourful image with a range of brightness, including clipped areas.
cv::Mat Colourful(int width, int height) {
  cv::Mat m(height, width, CV_32FC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const float u = static_cast<float>(x) / width, v = static_cast<float>(y) / height;
      m.at<cv::Vec3f>(y, x) =
          cv::Vec3f(6.0f * u * u, 0.5f * v + 0.05f, 0.3f * (1 - u) * v);
    }
  }
  return m;
}

uint8_t Red(const RenderedFrame& f, int x, int y) { return f.rgb.at<cv::Vec3b>(y, x)[0]; }

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(Sensor, SameSeedSameBytesDifferentSeedDifferentNoise) {
  Sensor::Options options;  // defaults: noise, bloom, vignetting on
  const Sensor sensor(options);
  const cv::Mat radiance = Colourful(320, 240);
  RenderedFrame a, b, c, d;
  sensor.Apply(radiance, 1.0, 42, 7, &a);
  sensor.Apply(radiance, 1.0, 42, 7, &b);
  sensor.Apply(radiance, 1.0, 43, 7, &c);
  sensor.Apply(radiance, 1.0, 42, 8, &d);
  EXPECT_TRUE(SameBytes(a.rgb, b.rgb));
  EXPECT_TRUE(SameBytes(a.gray, b.gray));
  EXPECT_TRUE(SameBytes(a.saturated, b.saturated));
  EXPECT_FALSE(SameBytes(a.rgb, c.rgb));  // other seed
  EXPECT_FALSE(SameBytes(a.rgb, d.rgb));  // other frame
  // The noise of two seeds is uncorrelated: the difference is not tiny.
  cv::Mat diff;
  cv::absdiff(a.rgb, c.rgb, diff);
  EXPECT_GT(cv::mean(diff)[1], 0.5);
}

TEST(Sensor, ThreadCountDoesNotChangeTheBytes) {
  Sensor::Options options;
  options.streak_strength = 0.05;
  cv::Mat radiance = Colourful(640, 480);
  cv::circle(radiance, cv::Point(400, 100), 4, cv::Scalar(5e4, 5e4, 4e4), -1);
  options.num_threads = 1;
  RenderedFrame serial, parallel, two;
  Sensor(options).Apply(radiance, 1.0, 5, 3, &serial);
  options.num_threads = 0;
  Sensor(options).Apply(radiance, 1.0, 5, 3, &parallel);
  options.num_threads = 2;
  Sensor(options).Apply(radiance, 1.0, 5, 3, &two);
  EXPECT_TRUE(SameBytes(serial.rgb, parallel.rgb));
  EXPECT_TRUE(SameBytes(serial.rgb, two.rgb));
  EXPECT_TRUE(SameBytes(serial.saturated, two.saturated));
}

TEST(Sensor, MidGreyMapsToTargetWithTheModelledNoise) {
  Sensor::Options options = PlainOptions();
  options.noise = true;
  options.full_well_electrons = 2000;  // noisy enough to dominate quantisation
  options.read_noise_electrons = 5;
  const Sensor sensor(options);
  const cv::Mat radiance = Uniform(256, 256, 0.37f);
  const double gain = sensor.MeteredGain(radiance);
  EXPECT_NEAR(gain * 0.37f, options.target_grey, 1e-9);

  const double expected = sensor.Encode(options.target_grey);
  RenderedFrame frame;
  sensor.Apply(radiance, gain, 1, 0, &frame);
  EXPECT_DOUBLE_EQ(frame.exposure_gain, gain);
  cv::Scalar mean, sd;
  cv::meanStdDev(frame.rgb, mean, sd);
  // Exposed-unit SD from the electrons, through the local slope of the curve.
  const double units_per_e = options.white_point / options.full_well_electrons;
  const double electrons = options.target_grey / units_per_e;
  const double sigma_exposed =
      units_per_e * std::sqrt(electrons + std::pow(options.read_noise_electrons, 2));
  const double h = 1e-3;
  const double slope =
      (sensor.Encode(options.target_grey + h) - sensor.Encode(options.target_grey - h)) /
      (2 * h);
  const double expected_sd = std::hypot(slope * sigma_exposed, std::sqrt(1.0 / 12.0));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mean[c], expected, 1.0) << "channel " << c;
    EXPECT_NEAR(sd[c], expected_sd, 0.08 * expected_sd) << "channel " << c;
  }
  std::cout << "mid grey: 8-bit " << expected << " (sRGB of "
            << sensor.ToneCurve(options.target_grey) << "), noise SD " << sd[1]
            << " levels, model " << expected_sd << "\n";

  // Without noise every pixel is the curve's value, within LUT rounding.
  options.noise = false;
  RenderedFrame clean;
  Sensor(options).Apply(radiance, gain, 1, 0, &clean);
  double lo, hi;
  cv::minMaxLoc(clean.rgb.reshape(1), &lo, &hi);
  EXPECT_NEAR(lo, expected, 1.0);
  EXPECT_NEAR(hi, expected, 1.0);
  EXPECT_EQ(cv::countNonZero(clean.saturated), 0);
}

TEST(Sensor, MeteringIgnoresASmallSunAndWeightsTheCentre) {
  const Sensor sensor(PlainOptions());
  cv::Mat sky = Uniform(640, 480, 0.5f);
  const double plain = sensor.MeteredGain(sky);
  cv::circle(sky, cv::Point(500, 80), 6, cv::Scalar(1e5, 1e5, 1e5), -1);
  EXPECT_NEAR(sensor.MeteredGain(sky) / plain, 1.0, 0.02);

  // A bright border ring counts less than the same area in the centre.
  cv::Mat border = Uniform(640, 480, 0.1f), centre = Uniform(640, 480, 0.1f);
  cv::rectangle(border, cv::Rect(0, 0, 640, 480), cv::Scalar(0.4, 0.4, 0.4), 60);
  const double ring_area = cv::countNonZero(border.reshape(1) > 0.2f) / 3.0;
  const int side = static_cast<int>(std::sqrt(ring_area));
  cv::rectangle(centre, cv::Rect(320 - side / 2, 240 - side / 2, side, side),
                cv::Scalar(0.4, 0.4, 0.4), -1);
  EXPECT_GT(sensor.MeteredGain(border), sensor.MeteredGain(centre));

  EXPECT_EQ(sensor.MeteredGain(Uniform(64, 48, 0.0f)), 1.0);  // nothing to meter
}

TEST(Sensor, BrightPixelBloomsIntoNeighboursAndSaturates) {
  Sensor::Options options = PlainOptions();
  const Sensor no_bloom(options);
  options.bloom_strength = 0.04;
  const Sensor bloom(options);
  cv::Mat radiance = Uniform(320, 240, 0.05f);
  const int cx = 160, cy = 120;
  radiance.at<cv::Vec3f>(cy, cx) = cv::Vec3f(2e4f, 2e4f, 2e4f);  // a glint
  RenderedFrame off, on;
  no_bloom.Apply(radiance, 1.0, 0, 0, &off);
  bloom.Apply(radiance, 1.0, 0, 0, &on);

  const uint8_t background = Red(off, 10, 10);
  EXPECT_EQ(Red(off, cx + 3, cy), background);  // no spill without bloom
  EXPECT_EQ(off.saturated.at<uint8_t>(cy, cx), 255);
  EXPECT_EQ(on.saturated.at<uint8_t>(cy, cx), 255);
  EXPECT_EQ(off.saturated.at<uint8_t>(cy, cx + 20), 0);
  for (int d : {2, 5, 10, 20}) {
    EXPECT_GT(Red(on, cx + d, cy), Red(off, cx + d, cy)) << "distance " << d;
    EXPECT_GT(Red(on, cx, cy - d), Red(off, cx, cy - d)) << "distance " << d;
  }
  // The halo fades with distance.
  EXPECT_GE(Red(on, cx + 2, cy), Red(on, cx + 5, cy));
  EXPECT_GE(Red(on, cx + 5, cy), Red(on, cx + 10, cy));
  EXPECT_GE(Red(on, cx + 10, cy), Red(on, cx + 40, cy));
  std::cout << "bloom profile (background " << int(background) << "):";
  for (int d : {1, 2, 3, 5, 8, 12, 20, 30, 50, 80})
    std::cout << " " << int(Red(on, cx + d, cy));
  std::cout << "\n";
}

TEST(Sensor, StreaksSpreadAlongRowsAndColumns) {
  Sensor::Options options = PlainOptions();
  options.streak_strength = 0.05;
  const Sensor sensor(options);
  cv::Mat radiance = Uniform(320, 240, 0.05f);
  const int cx = 160, cy = 120;
  radiance.at<cv::Vec3f>(cy, cx) = cv::Vec3f(2e4f, 2e4f, 2e4f);
  RenderedFrame frame;
  sensor.Apply(radiance, 1.0, 0, 0, &frame);
  const uint8_t background = Red(frame, 10, 10);
  EXPECT_GT(Red(frame, cx + 20, cy), background);
  EXPECT_GT(Red(frame, cx, cy + 20), background);
  EXPECT_EQ(Red(frame, cx + 14, cy + 14), background);  // off the cross
}

TEST(Sensor, VignettingDarkensCornersByTheExpectedRatio) {
  Sensor::Options options = PlainOptions();
  options.vignetting = 0.3;
  const Sensor sensor(options);
  const int w = 320, h = 240;
  RenderedFrame frame;
  const double centre_exposed = 1.0;
  sensor.Apply(Uniform(w, h, 1.0f), centre_exposed, 0, 0, &frame);
  // Pixel centres: the exact image centre falls between pixels, so compute
  // the model value for each pixel checked.
  auto expected = [&](int x, int y) {
    const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
    const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (cx * cx + cy * cy);
    const double k2 = 1.0 / std::sqrt(1.0 - options.vignetting) - 1.0;
    return sensor.Encode(centre_exposed / std::pow(1.0 + k2 * r2, 2));
  };
  for (auto [x, y] :
       std::vector<std::pair<int, int>>{{0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}}) {
    EXPECT_NEAR(Red(frame, x, y),
                sensor.Encode(centre_exposed * (1 - options.vignetting)), 0.75);
    EXPECT_NEAR(Red(frame, x, y), expected(x, y), 0.75);
  }
  EXPECT_NEAR(Red(frame, w / 2, h / 2), sensor.Encode(centre_exposed), 1.0);
  EXPECT_NEAR(Red(frame, 0, h / 2), expected(0, h / 2), 0.75);
  EXPECT_LT(Red(frame, 0, 0), Red(frame, 0, h / 2));
}

TEST(Sensor, ResponseIsMonotonic) {
  Sensor::Options options;
  options.noise = false;
  const Sensor sensor(options);
  // The curve itself, finely sampled from black to far past white.
  double previous = -1.0;
  for (double e = 0.0; e < 2 * options.white_point; e += 1e-4) {
    const double v = sensor.Encode(e);
    ASSERT_GE(v, previous) << "exposed " << e;
    previous = v;
  }
  EXPECT_DOUBLE_EQ(sensor.Encode(options.white_point), 255.0);
  EXPECT_DOUBLE_EQ(sensor.Encode(0.0), 0.0);

  // Whole frames (bloom and vignetting on) at increasing uniform radiance.
  int last = -1;
  for (double e = 1e-4; e < 1e3; e *= 1.05) {
    RenderedFrame frame;
    sensor.Apply(Uniform(64, 48, static_cast<float>(e)), 1.0, 0, 0, &frame);
    const int v = Red(frame, 5, 40);
    ASSERT_GE(v, last) << "radiance " << e;
    last = v;
  }
  EXPECT_EQ(last, 255);

  // A ramp in one frame: brighter columns never come out darker.
  Sensor::Options plain = PlainOptions();
  cv::Mat ramp(4, 1000, CV_32FC3);
  for (int x = 0; x < ramp.cols; ++x) {
    const float v = 1e-3f * std::pow(1.01f, static_cast<float>(x));
    for (int y = 0; y < ramp.rows; ++y) ramp.at<cv::Vec3f>(y, x) = cv::Vec3f(v, v, v);
  }
  RenderedFrame frame;
  Sensor(plain).Apply(ramp, 1.0, 0, 0, &frame);
  for (int x = 1; x < ramp.cols; ++x) ASSERT_GE(Red(frame, x, 2), Red(frame, x - 1, 2));
}

TEST(Sensor, GrayIsRec601LumaOfRgb) {
  const Sensor sensor{Sensor::Options{}};
  RenderedFrame frame;
  sensor.Apply(Colourful(320, 240), 1.0, 9, 1, &frame);
  cv::Mat reference;
  cv::cvtColor(frame.rgb, reference, cv::COLOR_RGB2GRAY);
  EXPECT_TRUE(SameBytes(frame.gray, reference));
  EXPECT_EQ(frame.gray.type(), CV_8UC1);
  EXPECT_EQ(frame.saturated.type(), CV_8UC1);
  // Saturated exactly where a channel reads 255.
  cv::Mat any255 = frame.rgb.reshape(1, frame.rgb.rows * frame.rgb.cols) == 255;
  cv::reduce(any255, any255, 1, cv::REDUCE_MAX);
  EXPECT_TRUE(SameBytes(frame.saturated, any255.reshape(1, frame.rgb.rows)));
  EXPECT_GT(cv::countNonZero(frame.saturated), 0);
}

TEST(Sensor, CheckRejectsBadOptions) {
  EXPECT_TRUE(Sensor::Options{}.Check());
  auto rejected = [](auto edit) {
    Sensor::Options o;
    edit(o);
    return !o.Check();
  };
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.read_noise_electrons = -1; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.full_well_electrons = 0; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.vignetting = 1.0; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.vignetting = -0.1; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.target_grey = 5.0; }));  // > white
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.white_point = -1; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.bloom_strength = NAN; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.bloom_radius = 0; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.streak_strength = -0.1; }));
  EXPECT_TRUE(rejected([](Sensor::Options& o) { o.num_threads = -1; }));
  Sensor::Options bad;
  bad.read_noise_electrons = -2;
  try {
    Sensor sensor(bad);
    FAIL() << "expected InputError";
  } catch (const slam::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("read_noise_electrons"), std::string::npos);
    EXPECT_EQ(e.where().field, "sensor.read_noise_electrons");
  }
}
}  // namespace
}  // namespace ptisim::sim
