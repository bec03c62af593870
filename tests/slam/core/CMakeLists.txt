ptisim_add_test(slam_core_camera_test SRCS camera_test.cc LINK slam_core)
ptisim_add_test(slam_core_transform_test SRCS transform_test.cc LINK slam_core)
ptisim_add_test(slam_core_image_io_test SRCS image_io_test.cc LINK slam_core)
