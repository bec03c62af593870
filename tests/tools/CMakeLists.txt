ptisim_add_test(tools_sweep_test SRCS sweep_test.cc LINK ptisim_tool_common)
ptisim_add_test(tools_campaign_test SRCS campaign_test.cc LINK ptisim_tool_common)
ptisim_add_test(tools_run_report_test SRCS run_report_test.cc LINK ptisim_tool_common)
ptisim_add_test(tools_simulation_test SRCS simulation_test.cc LINK ptisim_tool_common)
ptisim_add_test(tools_lighting_analysis_test SRCS lighting_analysis_test.cc LINK ptisim_tool_common)

# The command-line tests run the Release ptisim only: under the sanitizers
# they took 80 s of CI's time, and the libraries they drive are covered by
# the unit tests there (tools/test).
if(NOT PTISIM_SANITIZE)
  # tools_NAME runs NAME.sh against the Release ptisim, from the repository root.
  foreach(script ptisim_cli_test ptisim_slam_cli_test ptisim_hardening_cli_test
          ptisim_input_cli_test ptisim_sweep_cli_test readme_tour_test)
    add_test(NAME tools_${script}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:ptisim>
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
  set_tests_properties(tools_ptisim_slam_cli_test PROPERTIES LABELS "integration;heavy")
endif()
ptisim_add_test(tools_young_map_collapse_test SRCS young_map_collapse_test.cc
  LINK ptisim_tool_common LABELS integration heavy)

# Issue 27 (STYLE.md: short functions): no function in sim/, slam/ or tools/
# over 100 lines. It reads the source tree only, so every build runs it.
add_test(NAME tools_function_lengths
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check/function_lengths 100
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
