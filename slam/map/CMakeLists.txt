ptisim_add_library(slam_map
  SRCS features.cc map.cc
  PUBLIC_LINK slam_bow slam_core ptisim::opencv)
