#include "slam/semantic/batch_positioning.h"

#include <algorithm>
#include <cmath>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "slam/core/check.h"

namespace ptisim::slam {

bool BatchPositioningOptions::Check() const {
  return neighbours >= 1 && std::isfinite(stddev_multiplier) && min_points >= 2;
}

namespace {

// PCL works in float: the cloud is centred first so that large coordinates do
// not lose their precision (filtering and clustering are translation invariant).
pcl::PointCloud<pcl::PointXYZ>::Ptr CentredCloud(
    const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    PTISIM_CHECK(p.allFinite());
    mean += p;
  }
  mean /= double(std::max<size_t>(1, points.size()));
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3f q = (p - mean).cast<float>();
    cloud->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  }
  return cloud;
}

}  // namespace

std::optional<PositionedObject> PositionObject(const std::vector<Eigen::Vector3d>& points,
                                               const BatchPositioningOptions& options) {
  PTISIM_CHECK(options.Check());
  const int n = int(points.size());
  if (n < options.min_points) return std::nullopt;
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = CentredCloud(points);

  // Sec. 3.2.2: mean distance to the nearest 80 points; points beyond the mean
  // + 0.5 SD of those distances are outliers. PCL reads past its neighbour
  // list when fewer than k + 1 points exist, hence the clamp.
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
  filter.setInputCloud(cloud);
  filter.setMeanK(std::min(options.neighbours, n - 1));
  filter.setStddevMulThresh(options.stddev_multiplier);
  pcl::Indices kept;
  filter.filter(kept);
  if (int(kept.size()) < options.min_points) return std::nullopt;

  PositionedObject object;
  object.input_points = n;
  object.inliers.reserve(kept.size());
  for (const auto index : kept) {
    object.inliers.push_back(points[index]);
    object.centroid += points[index];
  }
  object.centroid /= double(object.inliers.size());
  return object;
}

std::vector<std::vector<Eigen::Vector3d>> SplitClusters(
    const std::vector<Eigen::Vector3d>& points, double tolerance, int min_points,
    double min_share) {
  PTISIM_CHECK(tolerance > 0.0 && min_points >= 1 && min_share >= 0.0);
  if (static_cast<int>(points.size()) < min_points) return {};
  const pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = CentredCloud(points);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(tolerance);
  extraction.setMinClusterSize(min_points);
  extraction.setMaxClusterSize(static_cast<int>(points.size()));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  extraction.extract(found);
  // Sorted for a deterministic order: size, then first (smallest) index.
  for (pcl::PointIndices& c : found) std::sort(c.indices.begin(), c.indices.end());
  std::sort(found.begin(), found.end(),
            [](const pcl::PointIndices& a, const pcl::PointIndices& b) {
              if (a.indices.size() != b.indices.size())
                return a.indices.size() > b.indices.size();
              return a.indices.front() < b.indices.front();
            });
  std::vector<std::vector<Eigen::Vector3d>> clusters;
  for (const pcl::PointIndices& c : found) {
    if (double(c.indices.size()) < min_share * double(found.front().indices.size()))
      break;
    std::vector<Eigen::Vector3d> cluster;
    cluster.reserve(c.indices.size());
    for (const auto index : c.indices) cluster.push_back(points[index]);
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace ptisim::slam
