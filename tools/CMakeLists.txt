ptisim_add_executable(ptisim
  SRCS ptisim/main.cc ptisim/common.cc ptisim/cmd_snapshot.cc ptisim/cmd_views.cc
       ptisim/cmd_export_gltf.cc ptisim/cmd_objects.cc ptisim/cmd_render.cc
  LINK sim_dataset sim_flight sim_lighting sim_segmenter sim_render sim_scene slam_core
       CLI11::CLI11 TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(ptisim PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

ptisim_add_benchmark(render_bench SRCS bench/render_bench.cc LINK sim_render embree TBB::tbb)
if(TARGET render_bench)
  target_compile_definitions(render_bench PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
