ptisim_add_executable(ptisim
  SRCS ptisim/main.cc ptisim/common.cc ptisim/cmd_snapshot.cc ptisim/cmd_views.cc
       ptisim/cmd_export_gltf.cc ptisim/cmd_objects.cc
  LINK sim_dataset sim_render sim_scene slam_core CLI11::CLI11)
target_compile_definitions(ptisim PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

ptisim_add_benchmark(render_bench SRCS bench/render_bench.cc LINK sim_render embree TBB::tbb)
if(TARGET render_bench)
  target_compile_definitions(render_bench PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
