ptisim_add_test(slam_pipeline_system_test SRCS system_test.cc
  LINK slam_pipeline slam_eval ptisim_tool_common LABELS integration heavy)
# slam-only (no sim/, no tools/): the ThreadSanitizer pass of tools/test builds just this.
ptisim_add_test(slam_pipeline_threads_test SRCS threads_test.cc
  LINK slam_pipeline slam_eval slam_testing LABELS integration heavy)
ptisim_add_test(slam_pipeline_semantic_system_test SRCS semantic_system_test.cc
  LINK slam_pipeline slam_eval ptisim_tool_common LABELS integration heavy)
ptisim_add_test(slam_pipeline_system_options_test SRCS system_options_test.cc
  LINK slam_pipeline)
