ptisim_add_library(sim_dataset
  SRCS objects_csv.cc rosbag_writer.cc sequence_writer.cc
  PUBLIC_LINK sim_lighting sim_render sim_scene sim_sensors slam_core slam_frontend ptisim::opencv
  PRIVATE_LINK nlohmann_json::nlohmann_json ptisim::rosbag)
