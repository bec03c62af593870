# Sensors beside the camera: the IMU and the GNSS receiver, from the exact motion
# of the trajectory.
ptisim_add_library(sim_sensors
  SRCS imu.cc gnss.cc
  PUBLIC_LINK sim_flight slam_core Eigen3::Eigen)
