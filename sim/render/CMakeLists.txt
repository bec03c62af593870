ptisim_add_library(sim_render
  SRCS sensor.cc
  PUBLIC_LINK sim_scene slam_core ptisim::opencv
  PRIVATE_LINK embree TBB::tbb)
