ptisim_add_library(slam_frontend
  SRCS orb_extractor.cc orb_matcher.cc tracker.cc tracker_init.cc
  PUBLIC_LINK slam_map slam_bow slam_geometry slam_optim slam_core ptisim::opencv)
