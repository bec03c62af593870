ptisim_add_library(sim_render
  SRCS embree_scene.cc ray_packets.cc renderer.cc sensor.cc shading.cc sun_sky.cc
  PUBLIC_LINK sim_scene slam_core ptisim::opencv
  PRIVATE_LINK embree TBB::tbb)
