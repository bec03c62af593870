// The simulated segmenter on synthetic frames with known masks: perfect is
// exact, outputs are deterministic and temporally coherent, holes follow
// glints, edges shift by the bias, small and distant strings are missed more,
// false blobs land on steel.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sim/segmenter/segmentation_metrics.h"
#include "sim/segmenter/segmenter.h"
#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

using Options = SimulatedSegmenter::Options;

// An all-sky frame of the given size with every ground-truth layer present.
RenderedFrame MakeFrame(int width = 320, int height = 240) {
  RenderedFrame f;
  f.instance = cv::Mat::zeros(height, width, CV_16UC1);
  f.object_class = cv::Mat::zeros(height, width, CV_8UC1);
  f.glint = cv::Mat::zeros(height, width, CV_8UC1);
  f.saturated = cv::Mat::zeros(height, width, CV_8UC1);
  f.depth = cv::Mat(height, width, CV_32FC1, std::numeric_limits<float>::infinity());
  return f;
}

// Paints an instance over `region` (a filled shape drawn into a 0/255 mask).
void Paint(RenderedFrame* f, const cv::Mat& region, uint16_t id, ObjectClass c,
           float depth_m = 3.0f) {
  f->instance.setTo(id, region);
  f->object_class.setTo(static_cast<int>(c), region);
  f->depth.setTo(depth_m, region);
}

cv::Mat Disc(const cv::Size& size, cv::Point centre, int radius) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  cv::circle(m, centre, radius, cv::Scalar(255), cv::FILLED);
  return m;
}

cv::Mat Box(const cv::Size& size, const cv::Rect& r) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  m(r).setTo(255);
  return m;
}

// Ground, a tower box, a fitting, three insulator strings and a glint.
RenderedFrame MakeTowerLikeFrame() {
  RenderedFrame f = MakeFrame();
  const cv::Size s = f.instance.size();
  Paint(&f, Box(s, {0, 180, 320, 60}), 1, ObjectClass::kGround, 10.0f);
  Paint(&f, Box(s, {140, 20, 40, 200}), 2, ObjectClass::kTower);
  Paint(&f, Box(s, {60, 40, 30, 10}), 3, ObjectClass::kFitting);
  for (int i = 0; i < 3; ++i) {
    cv::Mat string = cv::Mat::zeros(s, CV_8UC1);
    for (int d = 0; d < 3; ++d) {
      cv::ellipse(string, cv::Point(75 + 85 * i, 70 + 22 * d), cv::Size(22, 7), 0, 0, 360,
                  cv::Scalar(255), cv::FILLED);
    }
    cv::rectangle(string, cv::Rect(70 + 85 * i, 50, 10, 75), cv::Scalar(255), cv::FILLED);
    Paint(&f, string, static_cast<uint16_t>(10 + i), ObjectClass::kInsulator);
  }
  f.glint(cv::Rect(70, 85, 12, 8)).setTo(255);
  f.saturated(cv::Rect(240, 60, 6, 6)).setTo(255);
  return f;
}

Options Off() { return SimulatedSegmenter::Profile("perfect"); }

int CountDifferent(const cv::Mat& a, const cv::Mat& b) {
  return cv::countNonZero(a != b);
}

TEST(SimulatedSegmenter, PerfectPassesTheInsulatorMaskThrough) {
  const RenderedFrame f = MakeTowerLikeFrame();
  const SimulatedSegmenter perfect(Off());
  const cv::Mat truth = InsulatorTruth(f.object_class);
  ASSERT_GT(cv::countNonZero(truth), 1000);
  for (uint64_t seed : {1, 7}) {
    for (uint64_t frame : {0, 1, 500}) {
      const cv::Mat out = perfect.Segment(f, seed, frame);
      ASSERT_EQ(out.type(), CV_8UC1);
      EXPECT_EQ(CountDifferent(out, truth), 0);
    }
  }
}

TEST(SimulatedSegmenter, SameInputsAndSeedGiveIdenticalBytes) {
  const RenderedFrame f = MakeTowerLikeFrame();
  const Options o = SimulatedSegmenter::Profile("noisy");
  const cv::Mat a = SimulatedSegmenter(o).Segment(f, 42, 17);
  const cv::Mat b = SimulatedSegmenter(o).Segment(f, 42, 17);
  ASSERT_TRUE(a.isContinuous() && b.isContinuous());
  EXPECT_EQ(std::memcmp(a.data, b.data, a.total()), 0);
  EXPECT_GT(CountDifferent(a, SimulatedSegmenter(o).Segment(f, 43, 17)), 0);
  EXPECT_GT(cv::countNonZero(a != InsulatorTruth(f.object_class)), 0);
  const double max_label = cv::norm(a, cv::NORM_INF);
  EXPECT_EQ(max_label, 1.0);
}

TEST(SimulatedSegmenter, ConsecutiveFramesFailAlike) {
  const RenderedFrame f = MakeTowerLikeFrame();
  const SimulatedSegmenter s(SimulatedSegmenter::Profile("segnet-paper"));
  int near = 0, far = 0;
  for (uint64_t k = 100; k < 110; ++k) {
    near += CountDifferent(s.Segment(f, 3, k), s.Segment(f, 3, k + 1));
    far += CountDifferent(s.Segment(f, 3, k), s.Segment(f, 3, k + 200));
  }
  std::printf("pixels changed: %d to the next frame, %d to 200 frames later\n", near,
              far);
  EXPECT_GT(far, 0);
  EXPECT_LT(near, far / 3) << "near " << near << " far " << far;
}

TEST(SimulatedSegmenter, HolesAppearWhereGlintsAre) {
  RenderedFrame f = MakeFrame();
  const cv::Size s = f.instance.size();
  Paint(&f, Box(s, {40, 40, 200, 150}), 5, ObjectClass::kInsulator);
  const cv::Mat glint = Disc(s, {140, 115}, 20);
  f.glint.setTo(255, glint);
  Options o = Off();
  o.glint_hole_probability = 1.0;
  const cv::Mat out = SimulatedSegmenter(o).Segment(f, 1, 0);
  const cv::Mat truth = InsulatorTruth(f.object_class);
  EXPECT_EQ(cv::countNonZero(out & glint), 0);
  EXPECT_EQ(CountDifferent(out, truth & (glint == 0)), 0);

  // With the paper profile, the glint patch loses far more than the rest.
  const SimulatedSegmenter paper(SimulatedSegmenter::Profile("segnet-paper"));
  double in_glint = 0, elsewhere = 0;
  for (uint64_t k = 0; k < 20; ++k) {
    const cv::Mat p = paper.Segment(f, 9, 50 * k);
    in_glint +=
        cv::countNonZero(p & glint) / static_cast<double>(cv::countNonZero(glint));
    elsewhere += cv::countNonZero(p & truth & (glint == 0)) /
                 static_cast<double>(cv::countNonZero(truth & (glint == 0)));
  }
  EXPECT_LT(in_glint / 20, 0.6);
  EXPECT_GT(elsewhere / 20, 0.9);
}

TEST(SimulatedSegmenter, EdgeBiasErodesAndDilatesByWholePixels) {
  RenderedFrame f = MakeFrame();
  Paint(&f, Box(f.instance.size(), {100, 100, 40, 40}), 5, ObjectClass::kInsulator);
  Options o = Off();
  o.edge_bias_px = -2.0;
  EXPECT_EQ(cv::countNonZero(SimulatedSegmenter(o).Segment(f, 1, 0)), 36 * 36);
  // Dilation by 2 px (Euclidean): a 44 x 44 square less the 4 corner pixels
  // at distance sqrt(8) > 2.5 from the square.
  o.edge_bias_px = 2.0;
  EXPECT_EQ(cv::countNonZero(SimulatedSegmenter(o).Segment(f, 1, 0)), 44 * 44 - 4);
  // Noise of +-1.5 px around no bias moves the edge both ways, never further.
  o.edge_bias_px = 0.0;
  o.edge_noise_px = 1.5;
  const cv::Mat out = SimulatedSegmenter(o).Segment(f, 1, 0);
  const cv::Mat truth = InsulatorTruth(f.object_class);
  EXPECT_GT(cv::countNonZero(out & (truth == 0)), 0);
  EXPECT_GT(cv::countNonZero(truth & (out == 0)), 0);
  EXPECT_EQ(cv::countNonZero((out(cv::Rect(100, 100, 40, 40)) == 0) &
                             Box({40, 40}, {2, 2, 36, 36})),
            0);
  EXPECT_EQ(cv::countNonZero(out) - cv::countNonZero(out(cv::Rect(98, 98, 44, 44))), 0);
}

// Fraction of (frame, instance) pairs in which fewer than 10 % of the
// pixels of an instance with id in [first, last] were found.
double MissRate(const SimulatedSegmenter& s, const RenderedFrame& f, int first, int last,
                uint64_t frames = 400) {
  std::vector<int> area(last + 1, 0);
  for (auto it = f.instance.begin<uint16_t>(); it != f.instance.end<uint16_t>(); ++it) {
    if (*it >= first && *it <= last) ++area[*it];
  }
  int missed = 0, total = 0;
  for (uint64_t k = 0; k < frames; k += 4) {
    const cv::Mat out = s.Segment(f, 11, k);
    std::vector<int> found(last + 1, 0);
    for (int y = 0; y < out.rows; ++y) {
      const uint8_t* o = out.ptr<uint8_t>(y);
      const uint16_t* id = f.instance.ptr<uint16_t>(y);
      for (int x = 0; x < out.cols; ++x) {
        if (o[x] && id[x] <= last) ++found[id[x]];
      }
    }
    for (int id = first; id <= last; ++id) {
      missed += found[id] < 0.1 * area[id];
      ++total;
    }
  }
  return static_cast<double>(missed) / total;
}

TEST(SimulatedSegmenter, SmallAndDistantStringsAreMissedMore) {
  RenderedFrame f = MakeFrame(640, 480);
  const cv::Size s = f.instance.size();
  for (int i = 0; i < 12; ++i) {  // ids 1-12: ~80 px at 3 m; 13-24: ~1250 px at 30 m
    Paint(&f, Disc(s, {30 + 50 * i, 30}, 5), 1 + i, ObjectClass::kInsulator, 3.0f);
    Paint(&f, Disc(s, {30 + 50 * i, 400}, 20), 13 + i, ObjectClass::kInsulator, 30.0f);
  }
  for (int i = 0; i < 6; ++i) {  // ids 25-30: ~2800 px at 3 m
    Paint(&f, Disc(s, {50 + 100 * i, 200}, 30), 25 + i, ObjectClass::kInsulator, 3.0f);
  }
  const SimulatedSegmenter paper(SimulatedSegmenter::Profile("segnet-paper"));
  const double p_small = MissRate(paper, f, 1, 12),
               p_distant = MissRate(paper, f, 13, 24),
               p_large = MissRate(paper, f, 25, 30);
  std::printf("miss rate: small %.3f, large %.3f, distant %.3f\n", p_small, p_large,
              p_distant);
  EXPECT_GT(p_small, 0.2);
  EXPECT_GT(p_distant, 0.5);
  EXPECT_LT(p_large, 0.02);

  // With only the miss effect, the rate follows p = max / (1 + (A / A50)^k):
  // 0.4 at A = A50 with max 0.8.
  RenderedFrame row = MakeFrame(400, 64);
  for (int i = 0; i < 6; ++i) {
    Paint(&row, Disc(row.instance.size(), {32 + 64 * i, 32}, 30), 1 + i,
          ObjectClass::kInsulator);
  }
  Options o = Off();
  o.miss_max_probability = 0.8;
  o.miss_half_area_px = cv::countNonZero(row.instance == 1);
  const double p = MissRate(SimulatedSegmenter(o), row, 1, 6, 4000);
  std::printf("miss-only rate at the half area: %.3f\n", p);
  EXPECT_NEAR(p, 0.4, 0.1);
}

TEST(SimulatedSegmenter, FalseBlobsLandOnTheChosenClass) {
  RenderedFrame f = MakeFrame();
  const cv::Size s = f.instance.size();
  Paint(&f, Box(s, {0, 160, 320, 80}), 1, ObjectClass::kGround, 10.0f);
  const cv::Mat fitting = Box(s, {100, 60, 60, 20});
  Paint(&f, fitting, 2, ObjectClass::kFitting);
  Options o = Off();
  o.false_blobs_per_kpx[static_cast<int>(ObjectClass::kFitting)] = 2.0;  // 2.4 per frame
  o.false_blob_radius_px = 3.0;
  const SimulatedSegmenter seg(o);
  cv::Mat reach;
  cv::dilate(fitting, reach, cv::getStructuringElement(cv::MORPH_RECT, {11, 11}));
  int frames_with_blobs = 0;
  for (uint64_t k = 0; k < 200; k += 10) {
    const cv::Mat out = seg.Segment(f, 5, k);
    frames_with_blobs += cv::countNonZero(out) > 0;
    EXPECT_EQ(cv::countNonZero(out & (reach == 0)), 0);
  }
  EXPECT_GE(frames_with_blobs, 12);
}

TEST(SimulatedSegmenter, ProfilesAreValidAndUnknownNamesAreListed) {
  for (const std::string& name : SimulatedSegmenter::ProfileNames()) {
    EXPECT_TRUE(SimulatedSegmenter::Profile(name).Check()) << name;
  }
  EXPECT_EQ(
      SimulatedSegmenter(SimulatedSegmenter::Profile("segnet-paper")).latency_frames(),
      6);
  try {
    SimulatedSegmenter::Profile("segnet");
    FAIL() << "expected InputError";
  } catch (const slam::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("perfect, segnet-paper, noisy, poor"),
              std::string::npos)
        << e.what();
  }
  Options bad = Off();
  bad.glint_hole_probability = 1.5;
  EXPECT_FALSE(bad.Check());
  EXPECT_THROW(SimulatedSegmenter{bad}, slam::InputError);
}

}  // namespace
}  // namespace ptisim::sim
