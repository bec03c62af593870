ptisim_add_library(slam_pipeline
  SRCS semantic_mapper.cc system.cc system_options_io.cc
  PUBLIC_LINK slam_semantic slam_geo slam_loop slam_mapping slam_frontend slam_map slam_core Threads::Threads)
