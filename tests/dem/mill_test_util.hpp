#pragma once
// Small mills for the tests: a Φ1 × 0.3 m drum with 8 lifters of 50 mm, 40 mm ore.
#include <cmath>
#include <filesystem>
#include <string>

#include "dem_test_setup.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/io/config.hpp"

namespace sagmill::dem::test {

inline MillSpec small_mill(std::size_t ore = 150, double mu = 0.5) {
  MillSpec s;
  s.drum.diameter_m = 1.0;
  s.drum.length_m = 0.3;
  s.drum.shell_segments = 96;
  s.drum.axial_segments = 2;
  s.drum.lifters.count = 8;
  s.drum.lifters.height_m = 0.05;
  s.drum.lifters.top_width_m = 0.05;
  s.charge.ore_count = ore;
  s.charge.ore_diameter_m = 0.04;
  s.charge.seed = 7;
  s.charge.settle_max_time_s = 5.0;
  s.materials = table1(pair(0.5, mu, 0.05));
  s.simulation.model.rolling = "cdt";
  return s;
}

/// A MillSpec read from TOML text the way the apps read a config (unknown keys refused).
inline MillSpec spec_from(const std::string& text) {
  const io::Config cfg = io::Config::parse(text, "test.toml");
  MillSpec s = read_mill_spec(cfg.root(), std::filesystem::current_path());
  cfg.reject_unknown_keys();
  return s;
}

/// Critical speed √(g/R) of a drum of radius R (rad/s).
inline double critical_speed(double radius_m) {
  return sagmill::analytic::critical_speed_rad_s(radius_m);
}

}  // namespace sagmill::dem::test
