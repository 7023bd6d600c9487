#pragma once
// Shared set-up of the DEM tests: the paper's Table 1 materials with chosen pair values.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/engine/simulation.hpp"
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

/// 300 ore spheres (r 22–28 mm) on a 10 × 6 × 5 lattice of 60 mm around the axis of a
/// 0.5 m cylinder, with random velocities of up to 0.3 m/s plus `vz` along z (seed 5).
inline void add_ore_lattice(Simulation& sim, double vz = 0.0) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 6; ++j) {
      for (int l = 0; l < 5; ++l) {
        sim.add_particle({{0.06 * (i - 4.5), -0.36 + 0.06 * j, 0.06 * (l - 2)},
                          {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng) + vz},
                          {},
                          0.025 + 0.003 * u(rng),
                          kOre});
      }
    }
  }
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
