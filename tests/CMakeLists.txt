ptisim_add_test_pch()
ptisim_add_library(ptisim_testing
  SRCS testing/synthetic_scenes.cc
  PUBLIC_LINK sim_scene)
add_subdirectory(slam)
add_subdirectory(sim)
add_subdirectory(tools)
if(PTISIM_FUZZ)
  add_subdirectory(fuzz)
endif()
