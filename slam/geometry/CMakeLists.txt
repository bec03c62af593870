ptisim_add_library(slam_geometry
  SRCS triangulation.cc two_view_models.cc two_view_geometry.cc sim3_ransac.cc
  PUBLIC_LINK slam_core)
