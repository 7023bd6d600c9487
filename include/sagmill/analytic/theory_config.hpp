#pragma once
// The config of sag_theory (data/theory.toml): the drum, the speed table, the ball.
// In the library so that the configuration reference records it through the same reader
// the app uses.
#include "sagmill/io/config.hpp"

namespace sagmill::analytic {

struct TheoryConfig {
  double diameter_m = 6.0;
  double min_rad_s = 1.28;
  double max_rad_s = 1.64;
  double step_rad_s = 0.04;
  double ball_diameter_m = 0.1;
  double ball_density_kg_m3 = 7850.0;
  double gravity_m_s2 = 9.80665;
};

/// Reads [drum], [speed], [ball] and [physics]; the caller rejects unknown keys.
TheoryConfig read_theory_config(const io::ConfigSection& root);

}  // namespace sagmill::analytic
