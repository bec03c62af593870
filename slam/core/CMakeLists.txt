ptisim_add_library(slam_core
  SRCS camera.cc error.cc random.cc transform.cc
  PUBLIC_LINK Eigen3::Eigen)
