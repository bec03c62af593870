#include "tools/ptisim/lighting_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "slam/core/check.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {
namespace {

constexpr double kChangeWindowS = 1.0;  // light steps are measured over a second

// Relative change of the sun's luminance from `before` to `now`.
double RelativeChange(double before, double now) {
  return std::abs(now - before) / std::max({before, now, 1e-9});
}

}  // namespace

std::vector<double> LightingEvents(const std::vector<sim::LightingRecord>& light) {
  // Ramps last seconds, so each frame is compared with the one a second
  // earlier; an event covers the two seconds after it.
  constexpr double kHoldS = 2.0;
  const FailureLight::Options thresholds;
  std::vector<double> events;
  size_t j = 0;
  for (size_t i = 1; i < light.size(); ++i) {
    while (light[j].t_s < light[i].t_s - kChangeWindowS) ++j;
    const bool sun_step = RelativeChange(light[j].sun_luminance, light[i].sun_luminance) >
                          thresholds.luminance_change;
    const bool cloud_step = std::abs(light[i].cloud_coverage - light[j].cloud_coverage) >
                            thresholds.cloud_change;
    if ((sun_step || cloud_step) &&
        (events.empty() || light[i].t_s > events.back() + kHoldS))
      events.push_back(light[i].t_s);
  }
  return events;
}

FailureLight DescribeFailureLight(const std::vector<sim::LightingRecord>& light,
                                  double t_s, const FailureLight::Options& o) {
  PTISIM_CHECK(!light.empty());
  FailureLight f;
  f.t_s = t_s;
  // The record at the failure: the last one not after it (or the first).
  // lighting.csv rounds t_s to 6 digits: a few ms late still counts.
  constexpr double kToleranceS = 5e-3;
  const auto after =
      std::upper_bound(light.begin(), light.end(), t_s + kToleranceS,
                       [](double t, const sim::LightingRecord& r) { return t < r.t_s; });
  const size_t at =
      after == light.begin() ? 0 : static_cast<size_t>(after - light.begin()) - 1;
  f.sun_angle_deg = light[at].sun_angle_deg;
  f.saturated_fraction = std::max(light[at].saturated_fraction, 0.0);
  f.glint_fraction = std::max(light[at].glint_fraction, 0.0);
  size_t first = at;
  while (first > 0 && light[first - 1].t_s >= t_s - o.lead_s) --first;
  size_t j = 0;  // a second before record i
  for (size_t i = first; i <= at; ++i) {
    const sim::LightingRecord& r = light[i];
    if (r.sun_angle_deg >= 0.0 &&
        (f.min_sun_angle_deg < 0.0 || r.sun_angle_deg < f.min_sun_angle_deg))
      f.min_sun_angle_deg = r.sun_angle_deg;
    f.max_saturated_fraction = std::max(f.max_saturated_fraction, r.saturated_fraction);
    f.max_glint_fraction = std::max(f.max_glint_fraction, r.glint_fraction);
    while (light[j].t_s < r.t_s - kChangeWindowS) ++j;
    f.luminance_change = std::max(
        f.luminance_change, RelativeChange(light[j].sun_luminance, r.sun_luminance));
    f.cloud_change =
        std::max(f.cloud_change, std::abs(r.cloud_coverage - light[j].cloud_coverage));
  }
  if (f.min_sun_angle_deg >= 0.0 && f.min_sun_angle_deg < o.sun_angle_deg)
    f.conditions.push_back(
        Fmt("sun %.0f deg from the optical axis", f.min_sun_angle_deg));
  if (f.max_saturated_fraction > o.saturated_fraction)
    f.conditions.push_back(Fmt("saturated %.1f %%", 100.0 * f.max_saturated_fraction));
  if (f.max_glint_fraction > o.glint_fraction)
    f.conditions.push_back(Fmt("glints %.1f %%", 100.0 * f.max_glint_fraction));
  if (f.luminance_change > o.luminance_change)
    f.conditions.push_back(
        Fmt("sun luminance change %.0f %% in 1 s", 100.0 * f.luminance_change));
  if (f.cloud_change > o.cloud_change)
    f.conditions.push_back(Fmt("cloud cover change %.2f in 1 s", f.cloud_change));
  return f;
}

nlohmann::json ToJson(const FailureLight& f) {
  return {{"t_s", f.t_s},
          {"sun_angle_deg", f.sun_angle_deg},
          {"min_sun_angle_deg", f.min_sun_angle_deg},
          {"saturated_fraction", f.saturated_fraction},
          {"max_saturated_fraction", f.max_saturated_fraction},
          {"glint_fraction", f.glint_fraction},
          {"max_glint_fraction", f.max_glint_fraction},
          {"luminance_change", f.luminance_change},
          {"cloud_change", f.cloud_change},
          {"conditions", f.conditions}};
}

void AddFailureLight(const std::vector<sim::LightingRecord>& light,
                     nlohmann::json* report) {
  if (light.empty() || !report->contains("success")) return;
  nlohmann::json& success = (*report)["success"];
  if (!success.contains("failure_t_s")) return;
  success["light"] =
      ToJson(DescribeFailureLight(light, success["failure_t_s"].get<double>()));
}

std::string FailureLightSummary(const nlohmann::json& f) {
  std::string text;
  for (const nlohmann::json& c : f.value("conditions", nlohmann::json::array()))
    text += (text.empty() ? "" : ", ") + c.get<std::string>();
  if (text.empty()) text = "benign light";
  const double sun_angle_deg = f.value("sun_angle_deg", -1.0);
  const std::string sun = sun_angle_deg < 0
                              ? "sun angle unknown"
                              : Fmt("sun %.0f deg from the axis", sun_angle_deg);
  char at[160];
  std::snprintf(at, sizeof(at), " (at t = %.1f s: %s, saturated %.1f %%, glints %.1f %%)",
                f.value("t_s", 0.0), sun.c_str(),
                100.0 * f.value("saturated_fraction", 0.0),
                100.0 * f.value("glint_fraction", 0.0));
  return text + at;
}

}  // namespace ptisim::tools
