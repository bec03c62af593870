#pragma once
// Published numbers of the PTI-SLAM paper (Sensors 2022, 22, 7360) that
// PTI-Sim prints beside its own. Embedded here so nothing reads the paper at
// build or run time. They come from a real flight about a miniature 'T'
// tower (circumvolant path, 640x480, observation range 1-3.8 m).

namespace ptisim::slam::paper {

// One row of Table 2 ("The comparison of absolute trajectory error
// (meters)"): RMSE, mean, median, max, min and S.D. in metres.
struct AteRow {
  const char* method;     // "PTI-SLAM", "GPS", "GPS-alignment"
  const char* component;  // "x", "y", "z" (ENU axes) or "resultant"
  double rmse_m, mean_m, median_m, max_m, min_m, sd_m;
};

// Table 2, all rows.
inline constexpr AteRow kTable2[] = {
    {"GPS", "resultant", 7.7874, 7.7847, 7.8375, 8.1800, 7.2905, 0.2065},
    {"GPS", "x", 1.5370, 1.5254, 1.5160, 1.9826, 1.1034, 0.1885},
    {"GPS", "y", 5.4175, 5.4095, 5.4410, 5.9644, 4.7497, 0.2936},
    {"GPS", "z", 5.3788, 5.3784, 5.3839, 5.5642, 5.1226, 0.0696},
    {"GPS-alignment", "resultant", 0.3790, 0.3523, 0.3790, 0.6457, 0.0003, 0.1399},
    {"GPS-alignment", "x", 0.2010, 0.1629, 0.1594, 0.5271, 0.0001, 0.1177},
    {"GPS-alignment", "y", 0.3053, 0.2602, 0.2711, 0.6383, 0.0001, 0.1597},
    {"GPS-alignment", "z", 0.1004, 0.0855, 0.0820, 0.2581, 0.0003, 0.0526},
    {"PTI-SLAM", "resultant", 0.1447, 0.1219, 0.1058, 0.2693, 0.0085, 0.0779},
    {"PTI-SLAM", "x", 0.1192, 0.0921, 0.0798, 0.2119, 0.0009, 0.0757},
    {"PTI-SLAM", "y", 0.0787, 0.0598, 0.0448, 0.1803, 0.0005, 0.0512},
    {"PTI-SLAM", "z", 0.0230, 0.0176, 0.0129, 0.0515, 0.0003, 0.0148},
};

// One cell of Table 7 ("Comparison on robustness of algorithms"): success
// ratio over 10 runs (two datasets x five runs) and mean ATE RMSE.
struct RobustnessRow {
  const char* method;  // "LSD-SLAM", "Direct ORB-SLAM2", "ORB-SLAM2", "PTI-SLAM"
  const char* scene;   // "normal", "rapid rotation", "light change"
  int successes;       // successful runs
  int runs;            // runs attempted
  double ate_rmse_m;   // average ATE RMSE, m
};

// Table 7, all rows.
inline constexpr RobustnessRow kTable7[] = {
    {"LSD-SLAM", "normal", 6, 10, 0.3731},
    {"LSD-SLAM", "rapid rotation", 4, 10, 0.4126},
    {"LSD-SLAM", "light change", 3, 10, 0.4335},
    {"Direct ORB-SLAM2", "normal", 7, 10, 0.0911},
    {"Direct ORB-SLAM2", "rapid rotation", 3, 10, 0.2232},
    {"Direct ORB-SLAM2", "light change", 3, 10, 0.2159},
    {"ORB-SLAM2", "normal", 10, 10, 0.1083},
    {"ORB-SLAM2", "rapid rotation", 6, 10, 0.2332},
    {"ORB-SLAM2", "light change", 10, 10, 0.197},
    {"PTI-SLAM", "normal", 10, 10, 0.1279},
    {"PTI-SLAM", "rapid rotation", 6, 10, 0.2802},
    {"PTI-SLAM", "light change", 10, 10, 0.2150},
};

// Table 3 ("single-batch statistical filtering"): centroid error against the
// truth before and after the filter, m, and the point counts.
struct FilterEffect {
  double unfiltered_error_m, filtered_error_m;
  int unfiltered_points, filtered_points;
};
inline constexpr FilterEffect kTable3{0.66, 0.40, 7295, 5514};

// Table 4 ("object positioning by multi-frame fusion", 21 keyframes, 12
// batches, 1-3.8 m range): Euclidean error of the fused object, m.
struct FusedObjectError {
  double rmse_m, mean_m, median_m, sd_m;
};
inline constexpr FusedObjectError kTable4{0.3011, 0.2993, 0.2997, 0.0322};

// Table 5 ("sliding-window size N"): fused object error, batch times and
// points, for the normal and the extreme (against the sun) lighting.
struct WindowRow {
  const char* scene;  // "normal" or "extreme"
  int window;
  double error_m;  // -1: positioning failed
  double total_ms, depth_ms, positioning_ms;
  int points;  // -1: none
};
inline constexpr WindowRow kTable5[] = {
    {"normal", 6, 0.2855, 521, 488, 33, 4270},
    {"normal", 8, 0.2842, 601, 567, 34, 4437},
    {"normal", 10, 0.2845, 671, 637, 34, 4537},
    {"normal", 12, 0.2834, 740, 706, 34, 4626},
    {"normal", 15, 0.2856, 829, 795, 34, 4687},
    {"extreme", 6, -1, 402, 401, 1, -1},
    {"extreme", 8, 0.5479, 579, 575, 4, 388},
    {"extreme", 10, 0.5514, 702, 696, 6, 801},
    {"extreme", 12, 0.5625, 849, 842, 7, 948},
    {"extreme", 15, 0.6049, 958, 950, 8, 1114},
};

// Table 6 ("multiple view object positioning", manual segmentation): five
// single-batch observations numbered by depth error.
struct ObservationRow {
  double depth_error_m, location_error_m, slam_location_error_m,
      slam_orientation_error_deg, distance_m, centre_offset_px, keyframe_movement_m;
};
inline constexpr ObservationRow kTable6[] = {
    {0.0786, 0.0791, 0.0176, 1.9693, 2.224, 49.67, 0.8462},
    {0.1009, 0.1213, 0.0009, 3.2653, 1.8644, 73.83, 0.845},
    {0.1515, 0.1118, 0.0662, 2.3923, 3.443, 109.09, 1.8682},
    {0.1878, 0.143, 0.0724, 3.0785, 3.0254, 145.30, 1.2238},
    {0.1977, 0.1108, 0.0107, 1.9836, 4.1482, 79.14, 1.0855},
};

// Table 8 (runtime per module on the UAV's DJI Manifold 2-GPU), PTI-SLAM, ms.
struct ModuleTimes {
  double track_ms, segmentation_ms, semantic_positioning_ms, keyframe_period_s;
};
inline constexpr ModuleTimes kTable8{81.0, 291.0, 703.0, 0.65};

// Table 9 (geographical UAV positioning error, m), PTI-SLAM object-based row.
struct GeoError {
  double rmse_m, mean_m, max_m, min_m, sd_m;
};
inline constexpr GeoError kTable9{0.4094, 0.3865, 0.5952, 0.0989, 0.1351};

// Section 4.6.1: a run whose ATE RMSE exceeds this counts as failed, m.
constexpr double kFailureAteRmseM = 0.8;

}  // namespace ptisim::slam::paper
