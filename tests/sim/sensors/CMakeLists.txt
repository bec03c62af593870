ptisim_add_test(sim_sensors_imu_test SRCS imu_test.cc LINK sim_sensors)
ptisim_add_test(sim_sensors_gnss_test SRCS gnss_test.cc LINK sim_sensors)
