ptisim_add_library(slam_core
  SRCS camera.cc camera_yaml.cc csv.cc error.cc geodetic.cc gnss.cc image_io.cc output_dir.cc random.cc sequence.cc text_file.cc transform.cc
       yaml_reader.cc field_docs.cc
  PUBLIC_LINK Eigen3::Eigen ptisim::opencv yaml-cpp
  PRIVATE_LINK OpenImageIO::OpenImageIO GeographicLib::GeographicLib)
