#pragma once
// Ground truth of a scene's components as CSV text (objects.csv), and the
// surveyed prior positions with survey error (survey.csv) that
// geo-positioning receives.

#include <cstdint>
#include <string>

#include "sim/scene/scene.h"

namespace ptisim::sim {

// Header plus one row per component: instance, name, class, ENU centroid
// (m), unit axis, length (m), WGS84 latitude, longitude (deg), altitude (m).
std::string ObjectsCsv(const Scene& scene);

// The insulators only, as a surveyor would have them: each ENU centroid
// displaced by Gaussian error of `sigma_m` per axis (seeded), with WGS84.
// Columns: instance, name, class, east_m, north_m, up_m, sigma_m,
// latitude_deg, longitude_deg, altitude_m.
std::string SurveyCsv(const Scene& scene, double sigma_m, uint64_t seed);

}  // namespace ptisim::sim
