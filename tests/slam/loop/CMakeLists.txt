ptisim_add_test(slam_loop_loop_closer_test SRCS loop_closer_test.cc
  LINK slam_loop slam_eval slam_testing)
