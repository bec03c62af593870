ptisim_add_library(slam_eval
  SRCS association.cc object_error.cc observation_factors.cc report.cc success_rule.cc trajectory_alignment.cc trajectory_error.cc
  PUBLIC_LINK slam_core Eigen3::Eigen nlohmann_json::nlohmann_json)
