#include "slam/frontend/orb_matcher.h"

#include <gtest/gtest.h>

#include <vector>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

// A grid of level-0 keypoints, each with its own random descriptor.
struct Scene {
  std::vector<Eigen::Vector2d> pixels;
  cv::Mat descriptors;
};

Scene GridScene(const Camera& camera, int step_px, uint64_t seed) {
  Scene scene;
  Rng rng(seed);
  for (int y = step_px; y < camera.height - step_px; y += step_px) {
    for (int x = step_px; x < camera.width - step_px; x += step_px)
      scene.pixels.emplace_back(x, y);
  }
  scene.descriptors.create(static_cast<int>(scene.pixels.size()), 32, CV_8U);
  for (int r = 0; r < scene.descriptors.rows; ++r) {
    for (int c = 0; c < 32; ++c)
      scene.descriptors.at<uint8_t>(r, c) = static_cast<uint8_t>(rng.UniformInt(0, 255));
  }
  return scene;
}

// The scene's keypoints moved by `shift`, with bits [first_bit, first_bit +
// bit_count) of every descriptor inverted: a later view of the same corners.
Features View(const Camera& camera, const Scene& scene, const Eigen::Vector2d& shift,
              int first_bit, int bit_count) {
  std::vector<cv::KeyPoint> keypoints;
  for (const Eigen::Vector2d& p : scene.pixels) {
    keypoints.emplace_back(static_cast<float>(p.x() + shift.x()),
                           static_cast<float>(p.y() + shift.y()), 31.0f, 0.0f, 50.0f, 0);
  }
  cv::Mat descriptors = scene.descriptors.clone();
  for (int r = 0; r < descriptors.rows; ++r) {
    for (int bit = first_bit; bit < first_bit + bit_count; ++bit)
      descriptors.at<uint8_t>(r, bit / 8) ^= static_cast<uint8_t>(1u << (bit % 8));
  }
  return Features::From(std::move(keypoints), descriptors, camera,
                        ImageBounds::Of(camera));
}

int CountIdentityMatches(const std::vector<int>& matches) {
  int count = 0;
  for (size_t i = 0; i < matches.size(); ++i) count += matches[i] == static_cast<int>(i);
  return count;
}

OrbMatcher InitMatcher(const Camera& camera) {
  return OrbMatcher(camera, ScalePyramid::Make(8, 1.2), OrbMatcher::Options{0.9, true});
}

TEST(OrbMatcher, InitialisationWindowScalesWithTheFocalLength) {
  // A 150 px jump: outside a 100 px window at 640 px, inside it at 1280 px
  // (the same field of view: the same angle is twice the pixels).
  for (const int width : {640, 1280}) {
    const Camera camera = Camera::FromFov(width, width * 3 / 4, 78.0);
    const Scene scene = GridScene(camera, width / 8, 5);
    const Features first = View(camera, scene, {0, 0}, 0, 0);
    const Features moved = View(camera, scene, {150, 0}, 0, 10);
    std::vector<Eigen::Vector2d> predicted = first.pixels;
    const std::vector<int> matches =
        InitMatcher(camera).SearchForInitialization(first, moved, &predicted, 100.0);
    const int found = CountIdentityMatches(matches);
    if (width == 640) {
      EXPECT_EQ(found, 0);
    } else {
      EXPECT_EQ(found, first.size());
      // The predicted positions move to the matches.
      EXPECT_EQ(predicted[0], moved.pixels[0]);
    }
  }
}

}  // namespace
}  // namespace ptisim::slam
