ptisim_add_library(sim_lighting
  SRCS solar_position.cc exposure_controller.cc lighting.cc lighting_io.cc
       lighting_record.cc
  PUBLIC_LINK sim_render sim_scene slam_core)
