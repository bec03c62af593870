ptisim_add_library(slam_loop
  SRCS loop_closer.cc
  PUBLIC_LINK slam_frontend slam_bow slam_map slam_optim slam_geometry slam_core)
