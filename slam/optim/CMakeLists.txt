ptisim_add_library(slam_optim
  SRCS bundle_adjustment.cc pose_graph.cc pose_optimizer.cc sim3_lie.cc sim3_optimizer.cc
  PUBLIC_LINK slam_geometry slam_core
  PRIVATE_LINK Ceres::ceres)
