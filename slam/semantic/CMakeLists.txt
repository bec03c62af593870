ptisim_add_library(slam_semantic
  SRCS batch_positioning.cc direct_depth.cc grid_roi.cc object_map.cc
  PUBLIC_LINK slam_core Eigen3::Eigen ptisim::opencv
  PRIVATE_LINK ptisim::pcl)
