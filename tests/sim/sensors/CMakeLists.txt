ptisim_add_test(sim_sensors_imu_test SRCS imu_test.cc LINK sim_sensors)
