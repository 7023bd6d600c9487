// Uses the installed sagmill library through its public headers only.
#include <cstdio>

#include "sagmill/analytic/ball_trajectory.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/version.hpp"

int main() {
  const double wc = sagmill::analytic::critical_speed_rad_s(3.0);
  const auto t = sagmill::analytic::ball_trajectory(3.0, 1.5, 1.0, 9.80665);
  std::printf("sagmill %s: critical speed %.4f rad/s, drop height at 1.5 rad/s %.3f m\n",
              sagmill::kVersion, wc, t.drop_height_m);
  return t.drop_height_m > 0.0 ? 0 : 1;
}
