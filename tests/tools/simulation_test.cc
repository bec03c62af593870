// RenderAhead, the render thread of `ptisim run`: the same frames as
// rendering in turn, in order, and a clean stop when the consumer leaves
// early.

#include "tools/ptisim/simulation.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace ptisim::tools {
namespace {

SimulationOptions SmallFlight() {
  SimulationOptions o;
  o.scene.scene = DefaultScenePath();
  o.size = "96x72";
  return o;
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         cv::norm(a, b, cv::NORM_INF) == 0;
}

class RenderAheadDepth : public testing::TestWithParam<size_t> {};

TEST_P(RenderAheadDepth, GivesTheFramesOfRenderingInTurn) {
  constexpr int kFrames = 6, kStride = 3;
  Simulation in_turn(SmallFlight());
  Simulation ahead(SmallFlight());
  RenderAhead rendering(&ahead, kFrames, kStride, /*depth=*/GetParam());
  for (int k = 0; k < kFrames; ++k) {
    sim::RenderedFrame expected;
    const SimulatedFrame s = in_turn.Render(k * kStride, k, &expected);
    std::optional<RenderAhead::Item> item = rendering.Next();
    ASSERT_TRUE(item.has_value()) << "frame " << k;
    EXPECT_EQ(item->k, k);
    EXPECT_EQ(item->simulated.poses.t_ns, s.poses.t_ns);
    EXPECT_TRUE(SameImage(item->frame.rgb, expected.rgb)) << "frame " << k;
    EXPECT_TRUE(SameImage(item->simulated.segmentation, s.segmentation)) << "frame " << k;
    EXPECT_EQ(item->simulated.lighting.exposure_gain, s.lighting.exposure_gain);
    EXPECT_GT(item->render_ms, 0.0);
  }
  EXPECT_FALSE(rendering.Next().has_value());
  EXPECT_FALSE(rendering.Next().has_value());
}

// 0: in the caller's thread; 1 and 2: a thread ahead.
INSTANTIATE_TEST_SUITE_P(Depths, RenderAheadDepth, testing::Values(0, 1, 2));

TEST(RenderAhead, StopsWhenTheConsumerLeavesEarly) {
  Simulation simulation(SmallFlight());
  {
    RenderAhead rendering(&simulation, /*frames=*/50, /*stride=*/1, /*depth=*/1);
    ASSERT_TRUE(rendering.Next().has_value());
  }  // must not wait for the other 49 frames nor hang on the full queue
  SUCCEED();
}

}  // namespace
}  // namespace ptisim::tools
