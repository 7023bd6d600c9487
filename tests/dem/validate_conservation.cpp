// Conservation laws: energy of an elastic frictionless gas in a closed box, linear
// momentum of a free cluster with every dissipative sub-model switched on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "dem_test_setup.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;

// Spheres on a jittered lattice with random velocities of about `speed`.
void fill_lattice(Simulation& sim, int nx, int ny, int nz, double spacing, double radius,
                  double speed, unsigned seed, bool polydisperse = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const double r = polydisperse ? radius * (0.8 + 0.2 * (u(rng) + 1.0) / 2.0) : radius;
        sim.add_particle({{(i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing},
                          {speed * u(rng), speed * u(rng), speed * u(rng)},
                          {10.0 * u(rng), 10.0 * u(rng), 10.0 * u(rng)},
                          r,
                          kOre});
      }
    }
  }
}

// Velocity Verlet conserves energy up to an O(dt²) error, and Hertz contacts are only
// resolved by ~10 steps at the default 20 % of the Rayleigh time (drift there: a few
// 1e-4), so this runs at 5 % where the error is ~3e-5.
TEST(EnergyConservation, ElasticFrictionlessGasInClosedBox) {
  SimulationSettings s = no_gravity("none");
  s.model.tangential = "none";
  s.rayleigh_fraction = 0.05;
  Simulation sim(s, table1(pair(1.0, 0.0)));
  const double r = 0.0375, spacing = 0.1;
  fill_lattice(sim, 10, 10, 10, spacing, r, 2.0, 42);
  sim.add_wall(std::make_unique<BoxWall>(Vec3{0, 0, 0}, Vec3{1.0, 1.0, 1.0}, kLiner));
  sim.initialize();
  const double e0 = sim.kinetic_energy() + sim.potential_energy();
  std::size_t contacts_seen = 0;
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    sim.step(100);
    contacts_seen += sim.contact_count();
    const double e = sim.kinetic_energy() + sim.potential_energy();
    worst = std::max(worst, std::fabs(e - e0) / e0);
  }
  EXPECT_EQ(sim.step_count(), 10000u);
  EXPECT_GT(contacts_seen, 100u);  // the gas does collide
  EXPECT_GT(sim.rotational_kinetic_energy(), 0.0);
  std::printf("[measured] energy: worst relative error %.3e over 1e4 steps, %zu contacts seen\n",
              worst, contacts_seen);
  EXPECT_LT(worst, 1e-4) << "E0 = " << e0 << " J";
  RecordProperty("max_relative_energy_error", std::to_string(worst));
}

TEST(MomentumConservation, FreeClusterWithFrictionDampingAndRolling) {
  for (const char* rolling : {"cdt", "epsd"}) {
    Simulation sim(no_gravity(rolling), table1(pair(0.5, 0.5, 0.1)));
    // Dense enough that most spheres touch: spacing below one diameter.
    fill_lattice(sim, 8, 8, 8, 0.074, 0.0375, 1.0, 7, true);
    sim.initialize();
    const Vec3 p0 = sim.linear_momentum();
    double scale = 0.0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      scale += sim.particles().mass[i] * norm(sim.particles().velocity(i));
    }
    sim.step(2000);
    EXPECT_GT(sim.neighbor_rebuilds(), 1u);
    const Vec3 p1 = sim.linear_momentum();
    std::printf("[measured] momentum (%s): |dP| / sum(m|v|) = %.3e after 2000 steps\n", rolling,
                norm(p1 - p0) / scale);
    EXPECT_LT(norm(p1 - p0) / scale, 1e-13) << "rolling " << rolling;
  }
}

}  // namespace
