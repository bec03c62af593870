ptisim_add_library(sim_segmenter
  SRCS noise_field.cc segmentation_metrics.cc segmenter.cc segmenter_io.cc segmenter_profiles.cc
  PUBLIC_LINK sim_render slam_core ptisim::opencv)
