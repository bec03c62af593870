ptisim_add_test(sim_render_sensor_test SRCS sensor_test.cc LINK sim_render)
ptisim_add_test(sim_render_renderer_test SRCS renderer_test.cc LINK sim_render ptisim_testing)
ptisim_add_test(sim_render_trackability_test SRCS trackability_test.cc
  LINK sim_render ptisim_testing ptisim::opencv LABELS integration)
