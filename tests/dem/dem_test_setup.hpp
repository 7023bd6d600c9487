#pragma once
// Shared set-up of the DEM tests: the paper's Table 1 materials with chosen pair values.
#include "sagmill/dem/material.hpp"
#include "sagmill/dem/simulation.hpp"

namespace sagmill::dem::test {

/// Ids in the table returned by table1().
enum : int { kOre = 0, kSteel = 1, kLiner = 2 };

/// ore, steel, liner (Table 1; liner = steel), every pair set to `pair`.
inline MaterialTable table1(const Interaction& pair) {
  MaterialTable t;
  t.add({"ore", 2678.0, 2.3e7, 0.3});
  t.add({"steel", 7850.0, 1.0e10, 0.3});
  t.add({"liner", 7850.0, 1.0e10, 0.3});
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b)
      t.set_interaction(a, b, pair);
  }
  return t;
}

inline Interaction pair(double e, double mu, double mu_r = 0.0) {
  Interaction i;
  i.restitution = e;
  i.sliding_friction = mu;
  i.rolling_friction = mu_r;
  return i;
}

inline SimulationSettings no_gravity(const std::string& rolling = "none") {
  SimulationSettings s;
  s.gravity = {0.0, 0.0, 0.0};
  s.model.rolling = rolling;
  return s;
}

}  // namespace sagmill::dem::test
