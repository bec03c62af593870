# libFuzzer targets, one per parser (PTISIM_FUZZ; tools/fuzz builds, seeds
# and runs them). fuzz_TARGET is the program, TARGET_fuzz.cc its source.
# Coverage feedback (-fsanitize=fuzzer-no-link) for the libraries that hold
# the parsers, and only those: on every library, the hooks in the renderer's
# loops made sim_render_trackability_test take 101 s instead of 35 s, and
# code no input reaches only dilutes libFuzzer's signal. The unit
# tests link these libraries as before: the ASan runtime defines the hooks.
# A parser in another library: add it here.
foreach(library slam_core slam_bow slam_pipeline sim_scene sim_flight sim_lighting
                sim_segmenter ptisim_tool_common)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

ptisim_add_library(ptisim_fuzz_util SRCS fuzz_util.cc)
ptisim_add_test(fuzz_util_test SRCS fuzz_util_test.cc LINK ptisim_fuzz_util slam_core)

ptisim_add_fuzz_target(fuzz_scene_spec SRCS scene_spec_fuzz.cc LINK sim_scene)
ptisim_add_fuzz_target(fuzz_flight_plan SRCS flight_plan_fuzz.cc LINK sim_flight)
ptisim_add_fuzz_target(fuzz_lighting SRCS lighting_fuzz.cc LINK sim_lighting)
ptisim_add_fuzz_target(fuzz_slam_options SRCS slam_options_fuzz.cc LINK slam_pipeline)
ptisim_add_fuzz_target(fuzz_segmenter SRCS segmenter_fuzz.cc LINK sim_segmenter)
ptisim_add_fuzz_target(fuzz_gltf SRCS gltf_fuzz.cc LINK sim_scene)
ptisim_add_fuzz_target(fuzz_sequence SRCS sequence_fuzz.cc LINK slam_core)
ptisim_add_fuzz_target(fuzz_tum_trajectory SRCS tum_trajectory_fuzz.cc LINK slam_core)
ptisim_add_fuzz_target(fuzz_gnss SRCS gnss_fuzz.cc LINK slam_core)
ptisim_add_fuzz_target(fuzz_vocabulary SRCS vocabulary_fuzz.cc LINK slam_bow)
ptisim_add_fuzz_target(fuzz_sweep_results SRCS sweep_results_fuzz.cc LINK ptisim_tool_common)

# The seeds that no shipped file gives, from the project's own writers.
ptisim_add_executable(fuzz_seeds SRCS fuzz_seeds.cc
  LINK ptisim_fuzz_util ptisim_testing ptisim_tool_common slam_bow)
