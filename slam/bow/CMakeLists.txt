ptisim_add_library(slam_bow
  SRCS bow_vector.cc keyframe_database.cc vocabulary.cc
  PUBLIC_LINK slam_core ptisim::opencv)
