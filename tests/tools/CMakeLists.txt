add_test(NAME tools_ptisim_cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ptisim_cli_test.sh $<TARGET_FILE:ptisim>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
