add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(segmenter)
add_subdirectory(lighting)
add_subdirectory(flight)
add_subdirectory(sensors)
add_subdirectory(dataset)
# The readers' field records (docs/configuration.md) cover the shipped files.
ptisim_add_test(sim_reader_fields_test SRCS reader_fields_test.cc
  LINK sim_scene sim_flight sim_lighting sim_segmenter)
