#pragma once
// What a single-batch object observation's error depends on (Section 4.5.2,
// Table 6 of the paper): its depth error and absolute positioning error
// (APE) beside the SLAM's location and orientation error at the reference
// keyframe, the camera-to-object distance, the object's offset from the
// image centre and how far the keyframes of the batch moved. The paper finds
// the depth error growing with the distance and the offset, and the APE
// dominated by the orientation error; Correlation puts a number on each.

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace ptisim::slam {

// One observation, every position in the truth (ENU) frame: the estimate
// after the trajectory's alignment, the truth exact.
struct ObservationGeometry {
  Eigen::Vector3d object_est = Eigen::Vector3d::Zero();  // the batch's centroid
  Eigen::Vector3d camera_est = Eigen::Vector3d::Zero();  // reference keyframe centre
  Eigen::Vector3d object_true = Eigen::Vector3d::Zero();
  Eigen::Vector3d camera_true = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> batch_cameras_true;      // the batch's keyframe centres
  Eigen::Vector2d object_px = Eigen::Vector2d::Zero();  // its RoI centre, pixels
  Eigen::Vector2d image_centre_px = Eigen::Vector2d::Zero();
};

// Table 6's columns.
struct ObservationFactors {
  // | |object - camera| estimated - the same true |: the matching error,
  // free of where the SLAM put the camera (Section 4.5.2).
  double depth_error_m = 0.0;
  double location_error_m = 0.0;       // APE: |object_est - object_true|
  double slam_location_error_m = 0.0;  // |camera_est - camera_true|
  // Angle between the estimated and the true camera-to-object lines (the
  // paper's proxy for the SLAM's orientation error), degrees.
  double slam_orientation_error_deg = 0.0;
  double distance_m = 0.0;           // true camera-to-object distance
  double centre_offset_px = 0.0;     // object in the image from its centre
  double keyframe_movement_m = 0.0;  // farthest batch keyframe from the reference, true
};

ObservationFactors MeasureObservation(const ObservationGeometry& g);

// Pearson's correlation coefficient of `x` and `y` (same length); none with
// fewer than three pairs or when either has no spread.
std::optional<double> Correlation(const std::vector<double>& x,
                                  const std::vector<double>& y);

}  // namespace ptisim::slam
