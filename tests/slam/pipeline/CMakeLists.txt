ptisim_add_test(slam_pipeline_system_test SRCS system_test.cc
  LINK slam_pipeline slam_eval ptisim_tool_common LABELS integration heavy)
