# A tiny ray-cast renderer of textured rectangles for slam-only tests (no sim/).
ptisim_add_library(slam_testing SRCS textured_world.cc PUBLIC_LINK slam_core ptisim::opencv)
ptisim_add_test(slam_testing_textured_world_test SRCS textured_world_test.cc LINK slam_testing)
