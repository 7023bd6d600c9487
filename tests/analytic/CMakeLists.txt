sagmill_add_gtest(test_analytic
  SOURCES test_ball_trajectory.cpp test_critical_speed.cpp
  DEPS sagmill::analytic
  LABELS validation)
