ptisim_add_library(sim_scene
  SRCS scene.cc mesh_builder.cc textures.cc texture_paint.cc gltf_checks.cc gltf_common.cc gltf_export.cc
       gltf_import.cc scene_io.cc scene_assembler.cc scene_builder.cc tower_builder.cc
       environment_builder.cc
  PUBLIC_LINK slam_core Eigen3::Eigen
  PRIVATE_LINK yaml-cpp TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ptisim::opencv)
