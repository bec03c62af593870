#pragma once
// Reading a run against its light (lighting.csv's records): the instants
// where the light steps, marked on the ATE plot, and the light around the
// moment a run failed, which `ptisim stress` reports for each failed run.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/lighting/lighting_record.h"

namespace ptisim::tools {

// Instants where the light steps: the sun's luminance changes by more than
// 25 % within a second, or the cloud cover by more than 0.15; one event per
// two seconds at most. `light` in time order.
std::vector<double> LightingEvents(const std::vector<sim::LightingRecord>& light);

// What the camera faced in the seconds up to a failure.
struct FailureLight {
  struct Options {
    double lead_s =
        2.0;  // the failure's cause precedes its detection: look back this far
    double sun_angle_deg = 45.0;       // adverse: sun within this of the optical axis
    double saturated_fraction = 0.05;  // adverse: more of the image clipped
    double glint_fraction = 0.01;      // adverse: more of the image in glints
    double luminance_change = 0.25;    // adverse: sun luminance change within 1 s
    double cloud_change = 0.15;        // adverse: cloud cover change within 1 s
  };
  double t_s = 0.0;                     // the failure moment
  double sun_angle_deg = -1.0;          // optical axis to the sun at t_s; -1 unknown
  double min_sun_angle_deg = -1.0;      // smallest in the lead-up; -1 unknown
  double saturated_fraction = 0.0;      // at t_s
  double max_saturated_fraction = 0.0;  // largest in the lead-up
  double glint_fraction = 0.0;          // at t_s
  double max_glint_fraction = 0.0;      // largest in the lead-up
  double luminance_change = 0.0;  // largest relative sun luminance change within 1 s
  double cloud_change = 0.0;      // largest cloud cover change within 1 s
  // The adverse conditions found, e.g. "sun 12 deg from the optical axis";
  // empty when the light was benign (the failure was not the light's).
  std::vector<std::string> conditions;
};

// The light of the records within [t_s - lead_s, t_s] (the nearest record
// when none is). `light` in time order, not empty.
FailureLight DescribeFailureLight(const std::vector<sim::LightingRecord>& light,
                                  double t_s, const FailureLight::Options& options = {});

nlohmann::json ToJson(const FailureLight& f);
// Adds report.json's success.light for a failed run dated by the success
// rule (success.failure_t_s); nothing for a success or without records.
void AddFailureLight(const std::vector<sim::LightingRecord>& light,
                     nlohmann::json* report);
// One line: "sun 12 deg from the optical axis, saturated 7.1 %" or "benign light".
std::string FailureLightSummary(const nlohmann::json& f);

}  // namespace ptisim::tools
