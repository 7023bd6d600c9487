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

/// What sag_theory accepts, for the config's keys and its command-line options alike: wide
/// enough for any mill from a lab jar to the largest SAG mill, narrow enough that no result
/// overflows a double.
struct TheoryRanges {
  static io::Range diameter_m() { return {1e-3, 1e3}; }  ///< drum diameter
  static io::Range speed_rad_s() { return {0.0, 1e3}; }  ///< a speed of the table
  static io::Range step_rad_s() { return {1e-9, 1e3}; }  ///< the table's step
  static io::Range ball_diameter_m() { return {1e-4, 10.0}; }
  static io::Range density_kg_m3() { return {1.0, 1e5}; }
  static io::Range mass_kg() { return {1e-12, 1e6}; }  ///< --mass
  static io::Range gravity_m_s2() { return {1e-3, 1e3}; }
};

/// Reads [drum], [speed], [ball] and [physics]; the caller rejects unknown keys.
TheoryConfig read_theory_config(const io::ConfigSection& root);

}  // namespace sagmill::analytic
