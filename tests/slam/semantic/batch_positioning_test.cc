#include "slam/semantic/batch_positioning.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "slam/core/random.h"

namespace ptisim::slam {
namespace {

// A Gaussian blob of `count` points around `centre`, seeded.
std::vector<Eigen::Vector3d> Blob(const Eigen::Vector3d& centre, double sigma, int count,
                                  uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    points.push_back(centre +
                     sigma * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()));
  }
  return points;
}

TEST(PositionObject, RemovesFarOutliersAndFindsTheClusterCentroid) {
  const Eigen::Vector3d centre(0.4, -0.2, 5.0);
  std::vector<Eigen::Vector3d> points = Blob(centre, 0.05, 600, 1);
  // Background and estimation noise: 30 points scattered far away, pulling the
  // plain mean about 0.25 away from the cluster.
  Rng rng(2);
  for (int i = 0; i < 30; ++i) {
    points.push_back(centre + Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                                              rng.Uniform(3.0, 6.0)));
  }
  Eigen::Vector3d plain_mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) plain_mean += p;
  plain_mean /= double(points.size());
  ASSERT_GT((plain_mean - centre).norm(), 0.15);

  const auto object = PositionObject(points, BatchPositioningOptions());
  ASSERT_TRUE(object.has_value());
  EXPECT_EQ(object->input_points, 630);
  for (const Eigen::Vector3d& p : object->inliers) {
    EXPECT_LT((p - centre).norm(), 0.5) << "far outlier kept: " << p.transpose();
  }
  // The far points inflate the SD of the mean distances: the cluster stays whole.
  EXPECT_GE(object->inliers.size(), 590u);
  EXPECT_LT((object->centroid - centre).norm(), 0.01);
}

TEST(PositionObject, HalfAStandardDeviationTrimsAClustersSparseRim) {
  const std::vector<Eigen::Vector3d> points =
      Blob(Eigen::Vector3d(1, 0, 4), 0.05, 500, 6);
  const auto object = PositionObject(points, BatchPositioningOptions());
  ASSERT_TRUE(object.has_value());
  // Mean distance grows towards the rim: mean + 0.5 SD cuts off the outer shell.
  EXPECT_LT(object->inliers.size(), 450u);
  EXPECT_GT(object->inliers.size(), 250u);
  double kept_radius = 0.0;
  for (const Eigen::Vector3d& p : object->inliers) {
    kept_radius = std::max(kept_radius, (p - Eigen::Vector3d(1, 0, 4)).norm());
  }
  double max_radius = 0.0;
  for (const Eigen::Vector3d& p : points) {
    max_radius = std::max(max_radius, (p - Eigen::Vector3d(1, 0, 4)).norm());
  }
  EXPECT_LT(kept_radius, 0.8 * max_radius);
  EXPECT_LT((object->centroid - Eigen::Vector3d(1, 0, 4)).norm(), 0.01);
}

TEST(PositionObject, IsTranslationInvariantFarFromTheOrigin) {
  // Float precision in PCL: the cloud is centred before filtering.
  const std::vector<Eigen::Vector3d> near = Blob(Eigen::Vector3d::Zero(), 0.05, 300, 3);
  const Eigen::Vector3d shift(3.0e5, -2.0e5, 1.0e4);
  std::vector<Eigen::Vector3d> far;
  for (const Eigen::Vector3d& p : near) far.push_back(p + shift);
  const auto a = PositionObject(near, {});
  const auto b = PositionObject(far, {});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->inliers.size(), b->inliers.size());
  EXPECT_LT((b->centroid - shift - a->centroid).norm(), 1e-6);
}

TEST(PositionObject, TooFewPointsGiveNoPosition) {
  BatchPositioningOptions options;
  EXPECT_FALSE(PositionObject({}, options).has_value());
  EXPECT_FALSE(
      PositionObject(Blob(Eigen::Vector3d::Zero(), 0.1, 9, 4), options).has_value());
  // Enough input but too few inliers: 0.5 SD always trims a random blob.
  options.min_points = 30;
  EXPECT_FALSE(
      PositionObject(Blob(Eigen::Vector3d::Zero(), 0.1, 30, 7), options).has_value());
  options = BatchPositioningOptions();
  // Fewer points than neighbours + 1 still works: every other point is a neighbour.
  const auto few = PositionObject(Blob(Eigen::Vector3d(1, 2, 3), 0.1, 40, 5), options);
  ASSERT_TRUE(few.has_value());
  EXPECT_LT((few->centroid - Eigen::Vector3d(1, 2, 3)).norm(), 0.1);
}

TEST(PositionObject, OptionsAreChecked) {
  EXPECT_TRUE(BatchPositioningOptions().Check());
  BatchPositioningOptions bad;
  bad.neighbours = 0;
  EXPECT_FALSE(bad.Check());
  bad = BatchPositioningOptions();
  bad.min_points = 1;
  EXPECT_FALSE(bad.Check());
}

}  // namespace
}  // namespace ptisim::slam
