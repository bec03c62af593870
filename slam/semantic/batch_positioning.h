#pragma once
// Object positioning within a batch (PTI-SLAM Sec. 3.2.2): statistical outlier
// removal of an RoI's semi-dense point cloud, then its centroid; and the
// splitting of a RoI's cloud into the separate objects it may hold.

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace ptisim::slam {

struct BatchPositioningOptions {
  // Neighbours whose mean distance scores a point (paper: 80). With fewer
  // points than neighbours + 1, every other point is a neighbour.
  int neighbours = 80;
  // Points whose mean distance exceeds mean + this x SD are removed (paper: 0.5).
  double stddev_multiplier = 0.5;
  // Fewer input points, or fewer inliers left, give no position (>= 2).
  int min_points = 10;

  // True when every field is in range.
  bool Check() const;
};

// The position of one object in the batch's reference camera frame.
struct PositionedObject {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean of the inliers
  std::vector<Eigen::Vector3d> inliers;                // points kept by the filter
  int input_points = 0;                                // points before filtering
};

// PCL StatisticalOutlierRemoval then the centroid of what is left; nullopt
// when there are fewer than min_points points before or after filtering.
std::optional<PositionedObject> PositionObject(const std::vector<Eigen::Vector3d>& points,
                                               const BatchPositioningOptions& options);

// Euclidean clusters of a cloud (PCL EuclideanClusterExtraction): points
// closer than `tolerance` are linked. Clusters with fewer than `min_points`,
// or fewer than `min_share` x the largest one's, are dropped; the rest come
// largest first (ties: lowest first point index), as point lists.
std::vector<std::vector<Eigen::Vector3d>> SplitClusters(
    const std::vector<Eigen::Vector3d>& points, double tolerance, int min_points,
    double min_share);

}  // namespace ptisim::slam
