ptisim_add_test(sim_flight_trajectory_test SRCS trajectory_test.cc LINK sim_flight)
ptisim_add_test(sim_flight_flight_plan_io_test SRCS flight_plan_io_test.cc LINK sim_flight)
# Links the renderer for the Embree distance query on real built scenes.
ptisim_add_test(sim_flight_checkpoint_safety_test SRCS checkpoint_safety_test.cc
  LINK sim_flight sim_render)
