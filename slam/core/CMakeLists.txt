ptisim_add_library(slam_core
  SRCS camera.cc error.cc image_io.cc random.cc transform.cc
  PUBLIC_LINK Eigen3::Eigen ptisim::opencv
  PRIVATE_LINK OpenImageIO::OpenImageIO)
