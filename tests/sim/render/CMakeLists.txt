ptisim_add_test(sim_render_sensor_test SRCS sensor_test.cc LINK sim_render)
