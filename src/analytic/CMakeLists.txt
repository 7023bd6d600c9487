sagmill_add_module(analytic
  SOURCES ball_trajectory.cpp critical_speed.cpp theory_config.cpp
  PUBLIC_DEPS sagmill::io)
