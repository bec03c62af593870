ptisim_add_library(sim_scene
  SRCS scene.cc textures.cc gltf_io.cc
  PUBLIC_LINK slam_core Eigen3::Eigen
  PRIVATE_LINK yaml-cpp TinyGLTF::TinyGLTF ptisim::opencv)
