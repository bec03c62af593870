ptisim_add_test(slam_map_map_test SRCS map_test.cc LINK slam_map)
