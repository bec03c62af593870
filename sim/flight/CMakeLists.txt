# Flight plans and camera trajectories. The safety checks take the scene's
# distance query as a callback (sim/flight/safety.h), so this library does
# not link the renderer.
ptisim_add_library(sim_flight
  SRCS profiles.cc attitude.cc perturbation.cc trajectory.cc circumvolant.cc
       checkpoint.cc checkpoint_auto.cc handheld.cc safety.cc flight_plan.cc
       flight_plan_io.cc
  PUBLIC_LINK sim_scene slam_core Eigen3::Eigen)
