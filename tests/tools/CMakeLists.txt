add_test(NAME tools_ptisim_cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ptisim_cli_test.sh $<TARGET_FILE:ptisim>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME tools_ptisim_slam_cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ptisim_slam_cli_test.sh $<TARGET_FILE:ptisim>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_ptisim_slam_cli_test PROPERTIES LABELS "integration;heavy")
