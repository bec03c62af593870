# The pieces of the commands that tests reuse (simulated flight, SLAM results).
ptisim_add_library(ptisim_tool_common
  SRCS ptisim/common.cc ptisim/semantic_results.cc ptisim/simulation.cc ptisim/slam_results.cc
       ptisim/slam_session.cc ptisim/sweep.cc ptisim/chart.cc ptisim/run_report.cc
       ptisim/lighting_analysis.cc ptisim/campaign.cc
  PUBLIC_LINK sim_dataset sim_flight sim_lighting sim_segmenter sim_render sim_scene slam_eval
              slam_pipeline slam_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(ptisim_tool_common PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

ptisim_add_executable(ptisim
  SRCS ptisim/main.cc ptisim/cmd_snapshot.cc ptisim/cmd_views.cc
       ptisim/cmd_export_gltf.cc ptisim/cmd_objects.cc ptisim/cmd_render.cc
       ptisim/cmd_eval.cc ptisim/cmd_vocab.cc ptisim/cmd_slam.cc ptisim/cmd_run.cc
       ptisim/cmd_sweep.cc ptisim/cmd_docs.cc
  LINK ptisim_tool_common slam_frontend slam_bow TBB::tbb)
target_compile_definitions(ptisim PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PTISIM_SANITIZE)
  # No sanitizer test runs the tool (tests/tools/CMakeLists.txt).
  set_target_properties(ptisim PROPERTIES EXCLUDE_FROM_ALL ON)
else()
  # TBB's scalable allocator replaces glibc's malloc in the tool (the sanitizers
  # bring their own): Ceres, the map's containers and the threads' queues
  # allocate all the time. The default bench with the library preloaded took
  # 113.2 s of CPU against 117.7 s (one run each), with the same outputs.
  target_link_libraries(ptisim PRIVATE TBB::tbbmalloc_proxy)
endif()

ptisim_add_benchmark(render_bench SRCS bench/render_bench.cc LINK sim_render embree TBB::tbb)
if(TARGET render_bench)
  target_compile_definitions(render_bench PRIVATE PTISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

ptisim_add_benchmark(slam_bench SRCS bench/slam_bench.cc LINK ptisim_tool_common slam_pipeline)
ptisim_add_benchmark(optim_bench SRCS bench/optim_bench.cc LINK slam_optim)
ptisim_add_benchmark(semantic_bench SRCS bench/semantic_bench.cc LINK ptisim_tool_common slam_semantic)
