ptisim_add_library(slam_mapping
  SRCS local_mapper.cc
  PUBLIC_LINK slam_frontend slam_map slam_optim slam_geometry slam_core)
