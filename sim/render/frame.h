#pragma once
// What one render produces: the camera image and its exact ground truth.

#include <opencv2/core.hpp>

#include "slam/core/time.h"
#include "slam/core/transform.h"

namespace ptisim::sim {

struct RenderedFrame {
  slam::TimestampNs t_ns = 0;
  slam::Rigid3d world_from_cam;  // pose at mid-exposure
  cv::Mat radiance;  // CV_32FC3 linear RGB scene radiance (before the sensor), W/sr/m^2
                     // units of the sun
  cv::Mat rgb;       // CV_8UC3 sRGB in RGB channel order (not OpenCV's BGR)
  cv::Mat gray;      // CV_8UC1 luma of rgb
  cv::Mat depth;     // CV_32FC1 metres along the optical axis, +inf for sky
  cv::Mat instance;  // CV_16UC1 instance id, 0 for sky
  cv::Mat object_class;  // CV_8UC1 sim::ObjectClass value
  cv::Mat normal;        // CV_32FC3 world-frame unit normal, 0 for sky
  cv::Mat saturated;     // CV_8UC1 255 where any channel clipped at the sensor
  cv::Mat glint;         // CV_8UC1 255 where a specular highlight dominates and is bright
  double exposure_gain = 1.0;  // radiance-to-sensor multiplier used for this frame
  double metered_gain = 1.0;   // the gain this frame's own metering asks for (auto exposure
                               // uses it for the next frame, as cameras do)
};

}  // namespace ptisim::sim
