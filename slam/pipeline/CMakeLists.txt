ptisim_add_library(slam_pipeline
  SRCS system.cc system_options_io.cc
  PUBLIC_LINK slam_loop slam_mapping slam_frontend slam_map slam_core Threads::Threads)
