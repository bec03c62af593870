ptisim_add_library(slam_geo
  SRCS geo_positioner.cc gnss_prior.cc object_matching.cc survey.cc survey_association.cc
  PUBLIC_LINK slam_core Eigen3::Eigen)
