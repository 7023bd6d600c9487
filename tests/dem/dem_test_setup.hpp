#pragma once
// Shared set-up of the DEM tests: the paper's Table 1 materials with chosen pair values.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "sagmill/dem/material.hpp"
#include "sagmill/dem/simulation.hpp"
#include "sagmill/io/checkpoint_file.hpp"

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

/// The complete state of `sim` as checkpoint bytes (Simulation::save_state, serialised).
inline std::string checkpoint_bytes(const Simulation& sim) {
  io::CheckpointFile file;
  sim.save_state(file);
  return file.serialize();
}

/// Every byte of the particle state equal: positions, velocities, angular velocities,
/// forces, torques, ids, in index order.
inline void expect_same_particle_bytes(const ParticleData& a, const ParticleData& b,
                                       const std::string& what = "") {
  ASSERT_EQ(a.size(), b.size()) << what;
  const std::size_t bytes = a.size() * sizeof(double);
  for (const auto& [u, v] : {std::pair{&a.x, &b.x},
                             {&a.y, &b.y},
                             {&a.z, &b.z},
                             {&a.vx, &b.vx},
                             {&a.vy, &b.vy},
                             {&a.vz, &b.vz},
                             {&a.wx, &b.wx},
                             {&a.wy, &b.wy},
                             {&a.wz, &b.wz},
                             {&a.fx, &b.fx},
                             {&a.fy, &b.fy},
                             {&a.fz, &b.fz},
                             {&a.tx, &b.tx},
                             {&a.ty, &b.ty},
                             {&a.tz, &b.tz}}) {
    EXPECT_EQ(std::memcmp(u->data(), v->data(), bytes), 0) << what;
  }
  EXPECT_EQ(std::memcmp(a.id.data(), b.id.data(), a.size() * sizeof(std::uint64_t)), 0) << what;
}

}  // namespace sagmill::dem::test
