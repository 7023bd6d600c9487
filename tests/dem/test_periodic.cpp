// The engine's periodic z boundary: collisions across it equal collisions in the middle of
// the box, a periodic gas conserves momentum and is thread-count independent, a particle
// leaving through z_hi comes back through z_lo, contact history survives the boundary and
// the wrap, checkpoints of periodic runs resume bit-identically, bad settings are refused.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <set>
#include <string>

#include "dem_test_setup.hpp"
#include "sagmill/dem/drum/cylinder_wall.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;

SimulationSettings periodic(double lo, double hi, const std::string& rolling = "none") {
  SimulationSettings s = no_gravity(rolling);
  s.periodic_z = {true, lo, hi};
  return s;
}

double rel(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

// Every pair within r_i + r_j + skin by the minimum image listed exactly once, at the smaller
// stable id; positions wrapped into [lo, hi). Periods of exactly 3 cells and of many.
TEST(PeriodicZ, NeighborListMatchesBruteForceWithTheMinimumImage) {
  for (const double period : {3.0 * (2 * 0.03 + 0.005) + 1e-9, 0.5, 1.7}) {
    SCOPED_TRACE(period);
    ParticleData p;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double lo = -0.3;
    for (std::uint64_t i = 0; i < 2500; ++i) {
      // z spread over three periods around the box: the build wraps them.
      p.push_back({u(rng) * 0.6, u(rng) * 0.4, lo + (3.0 * u(rng) - 1.0) * period}, {}, {},
                  0.01 + 0.02 * u(rng), 1.0, 1.0, 0, i);
    }
    NeighborList nl;
    nl.set_periodic_z({true, lo, lo + period});
    std::vector<std::uint32_t> order;
    const double skin = 0.005;
    nl.build(p, skin, true, order);
    std::set<std::pair<std::uint64_t, std::uint64_t>> listed, expected;
    std::size_t across = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_GE(p.z[i], lo);
      EXPECT_LT(p.z[i], lo + period);
      for (auto s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
        const auto j = nl.neighbors()[s];
        EXPECT_GT(p.id[j], p.id[i]);
        EXPECT_TRUE(listed.insert({p.id[i], p.id[j]}).second) << "listed twice";
        across += std::abs(p.z[i] - p.z[j]) > 0.5 * period;
      }
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (p.id[j] <= p.id[i]) continue;
        const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
        double dz = std::fmod(std::abs(p.z[i] - p.z[j]), period);
        dz = std::min(dz, period - dz);
        const double cut = p.radius[i] + p.radius[j] + skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut) expected.insert({p.id[i], p.id[j]});
      }
    }
    EXPECT_EQ(listed, expected);
    EXPECT_GT(across, 20u);  // pairs found through the boundary
  }
}

// Two spheres meeting obliquely (with spin and friction) either in the middle of the box
// [-0.5, 0.5) (around z = 0) or straddling z = 0.5 ≡ -0.5. The second configuration is the first
// shifted by half a period, so the motion relative to the box differs and the physics must not.
TEST(PeriodicZ, CollisionAcrossTheBoundaryEqualsTheSameCollisionInTheMiddle) {
  struct Result {
    Vec3 v[2], w[2], z_relative;
    std::size_t rebuilds = 0;
    double min_z = 1.0, max_z = -1.0;
  };
  auto run = [](double shift) {
    Simulation sim(periodic(-0.5, 0.5, "cdt"), table1(pair(0.5, 0.4, 0.05)));
    auto wrap = [&](double z) { return z - std::floor(z + 0.5); };
    sim.add_particle({{0.0, 0.0, wrap(-0.06 + shift)}, {0.1, 0.0, 1.2}, {0, 3, 0}, 0.0375, kOre});
    sim.add_particle({{0.03, 0.015, wrap(0.04 + shift)}, {-0.2, 0.1, -0.8}, {5, 0, 0}, 0.04, kOre});
    sim.initialize();
    Result r;
    // 0.12 s: they approach (0.1 m gap closing at 2 m/s), collide and separate.
    const auto steps = static_cast<std::uint64_t>(0.12 / sim.time_step());
    for (std::uint64_t k = 0; k < steps; ++k) {
      sim.step();
      const auto& p = sim.particles();
      for (std::size_t i = 0; i < 2; ++i) {
        r.min_z = std::min(r.min_z, p.z[i]);
        r.max_z = std::max(r.max_z, p.z[i]);
      }
    }
    EXPECT_EQ(sim.pair_contact_count(), 0u);  // separated again
    const auto& p = sim.particles();
    for (std::uint64_t id = 0; id < 2; ++id) {
      const std::size_t i = sim.index_of(id);
      r.v[id] = p.velocity(i);
      r.w[id] = p.angular_velocity(i);
    }
    const std::size_t a = sim.index_of(0), b = sim.index_of(1);
    r.z_relative = {p.x[b] - p.x[a], p.y[b] - p.y[a], p.z[b] - p.z[a]};
    r.z_relative.z -= std::round(r.z_relative.z);  // minimum image of the separation
    r.rebuilds = sim.neighbor_rebuilds();
    return r;
  };
  const Result middle = run(0.0), boundary = run(0.5);
  // The collision happened: velocities changed a lot.
  EXPECT_LT(middle.v[0].z, 0.5);
  EXPECT_GT(middle.v[1].z, -0.3);
  // The middle run never came near the boundary; the other one straddled it.
  EXPECT_GT(middle.min_z, -0.2);
  EXPECT_LT(middle.max_z, 0.2);
  EXPECT_LT(boundary.min_z, -0.4);
  EXPECT_GT(boundary.max_z, 0.4);
  // The floor is the rounding of the positions: z ≈ ±0.5 carries ulp 1.1e-16 m against
  // ~1e-17 m near 0, and over the ~500 steps of the run that moves overlaps of ~1e-3 m by
  // ~1e-15 m (measured: 1.1e-12 relative in the worst velocity component).
  for (int i = 0; i < 2; ++i) {
    for (const auto& [a, b] :
         {std::pair{middle.v[i], boundary.v[i]}, {middle.w[i], boundary.w[i]}}) {
      EXPECT_LT(rel(a.x, b.x), 3e-12) << i << ": " << a.x << " vs " << b.x;
      EXPECT_LT(rel(a.y, b.y), 3e-12) << i << ": " << a.y << " vs " << b.y;
      EXPECT_LT(rel(a.z, b.z), 3e-12) << i << ": " << a.z << " vs " << b.z;
    }
  }
  EXPECT_NEAR(middle.z_relative.z, boundary.z_relative.z, 1e-12);
  EXPECT_NEAR(middle.z_relative.x, boundary.z_relative.x, 1e-12);
}

// A sphere flying along +z leaves through z_hi and comes back through z_lo (and along −z
// the other way), wrapped at the list rebuilds; its unwrapped path is a straight line.
TEST(PeriodicZ, AParticleLeavingThroughZHiComesBackThroughZLo) {
  for (const double vz : {3.0, -3.0}) {
    SCOPED_TRACE(vz);
    Simulation sim(periodic(-0.2, 0.3), table1(pair(0.5, 0.5)));
    const double z0 = 0.25;
    sim.add_particle({{0, 0, z0}, {0, 0, vz}, {}, 0.03, kOre});
    sim.add_particle({{1.0, 0, 0}, {}, {}, 0.03, kOre});  // far away in x: no contact
    sim.initialize();
    double last = z0;
    int wraps = 0;
    const auto steps = static_cast<std::uint64_t>(0.5 / sim.time_step());
    for (std::uint64_t k = 0; k < steps; ++k) {
      sim.step();
      const double z = sim.particles().z[sim.index_of(0)];
      if (std::abs(z - last) > 0.25) {  // a jump by one period
        ++wraps;
        EXPECT_NEAR(last - z, vz > 0 ? 0.5 : -0.5, 0.01);
      }
      last = z;
      // Wrapped at rebuilds: never more than the skin outside the box.
      EXPECT_GE(z, -0.2 - sim.skin());
      EXPECT_LT(z, 0.3 + sim.skin());
    }
    // 1.5 m of flight in a 0.5 m period: three crossings.
    EXPECT_EQ(wraps, 3);
    const double unwrapped = z0 + vz * sim.time();
    const double z = sim.particles().z[sim.index_of(0)];
    EXPECT_NEAR(z - unwrapped - 0.5 * std::round((z - unwrapped) / 0.5), 0.0, 1e-9);
    const double* ref = sim.neighbor_list().reference_z();
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
      EXPECT_GE(ref[i], -0.2);
      EXPECT_LT(ref[i], 0.3);
    }
  }
}

// A dense periodic gas with friction, damping and rolling resistance and no walls (no
// gravity): linear momentum is conserved to rounding, many pairs straddle the boundary and
// many particles are wrapped, and 1 and 2 threads give the same bytes.
std::unique_ptr<Simulation> periodic_gas(int threads, const std::string& rolling, int nxy = 14,
                                         int nz = 12) {
  omp_set_num_threads(threads);
  SimulationSettings s = periodic(0.0, nz * 0.08, rolling);
  s.reorder_every = 2;
  auto sim = std::make_unique<Simulation>(s, table1(pair(0.5, 0.5, 0.05)));
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Default 14 × 14 × 12 = 2352 spheres (above kSerialBelow: loops run on two threads).
  for (int i = 0; i < nxy; ++i) {
    for (int j = 0; j < nxy; ++j) {
      for (int k = 0; k < nz; ++k) {
        const double c = 0.5 * (nxy - 1);
        sim->add_particle({{0.08 * (i - c), 0.08 * (j - c), 0.08 * k + 0.001 * u(rng)},
                           {u(rng), u(rng), 2.0 + u(rng)},
                           {5.0 * u(rng), 5.0 * u(rng), 5.0 * u(rng)},
                           0.035 + 0.004 * u(rng),
                           kOre});
      }
    }
  }
  return sim;
}

TEST(PeriodicZ, GasConservesMomentumAndWrapsParticles) {
  auto sim = periodic_gas(1, "epsd", 8, 10);  // 640 spheres
  omp_set_num_threads(omp_get_num_procs());
  sim->initialize();
  const Vec3 p0 = sim->linear_momentum();
  double scale = 0.0;  // Σ m |v|: the size of the terms being summed
  const ParticleData& p = sim->particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    scale += p.mass[i] * norm(p.velocity(i));
  std::set<std::uint64_t> wrapped;
  std::size_t straddling = 0, max_contacts = 0;
  const double period = 10 * 0.08;
  for (int block = 0; block < 20; ++block) {
    std::vector<double> z_before(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      z_before[p.id[i]] = p.z[i];
    sim->step(50);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (std::abs(p.z[i] - z_before[p.id[i]]) > 0.5 * period) wrapped.insert(p.id[i]);
    }
    max_contacts = std::max(max_contacts, sim->pair_contact_count());
    const NeighborList& nl = sim->neighbor_list();
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (auto s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
        straddling += nl.touching()[s] && std::abs(p.z[i] - p.z[nl.neighbors()[s]]) > 0.5 * period;
      }
    }
  }
  const Vec3 p1 = sim->linear_momentum();
  std::printf(
      "[measured] periodic gas: %zu of %zu wrapped, %zu straddling contacts seen, "
      "max %zu contacts; |dP| = %.3g, %.3g, %.3g of sum m|v| = %.4g\n",
      wrapped.size(), p.size(), straddling, max_contacts, p1.x - p0.x, p1.y - p0.y, p1.z - p0.z,
      scale);
  EXPECT_GT(wrapped.size(), p.size() / 3);  // ~0.4 m of drift in z per particle
  EXPECT_GT(straddling, 20u);
  EXPECT_GT(max_contacts, 100u);
  EXPECT_GT(std::abs(p0.z), 0.1 * scale);  // a net drift along z to carry
  EXPECT_LT(std::abs(p1.x - p0.x), 1e-13 * scale);
  EXPECT_LT(std::abs(p1.y - p0.y), 1e-13 * scale);
  EXPECT_LT(std::abs(p1.z - p0.z), 1e-13 * scale);
}

TEST(PeriodicZ, BitIdenticalForOneAndTwoThreads) {
  for (const char* rolling : {"cdt", "epsd"}) {
    SCOPED_TRACE(rolling);
    auto one = periodic_gas(1, rolling);
    one->step(200);
    auto two = periodic_gas(2, rolling);
    two->step(200);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_GT(one->reorders(), 1u);
    ASSERT_GT(one->particles().size(), kSerialBelow);
    expect_same_particle_bytes(one->particles(), two->particles(), rolling);
    EXPECT_EQ(one->contact_count(), two->contact_count());
  }
}

// A sheared, sticking pair straddling the boundary and drifting along z, its list rebuilt
// (and its particles wrapped) at every step: the same tangential force as the same pair
// far from any boundary in an open box, and not zero (the history was kept).
TEST(PeriodicZ, PairHistorySurvivesTheBoundaryAndTheWrap) {
  auto run = [](bool periodic_box) {
    SimulationSettings s = periodic_box ? periodic(0.0, 0.5) : no_gravity();
    s.reorder_every = 1;
    Simulation sim(s, table1(pair(0.5, 0.8)));
    // Periodic: the first sphere is wrapped during the contact (it crosses 0.5 in the
    // second step), the second one already at initialize (it starts at 0.5738).
    const double z = periodic_box ? 0.4995 : 0.2;
    sim.add_particle({{0, 0, z}, {0, 0, 3.0}, {}, 0.0375, kOre});
    sim.add_particle({{0, 0, z + 0.0748}, {0, 0.002, 3.0}, {}, 0.0375, kOre});
    sim.add_particle({{0.5, 0, 0.1}, {}, {}, 0.0375, kOre});
    std::vector<double> fy;
    for (int k = 0; k < 4; ++k) {
      sim.request_rebuild();
      sim.step();
      EXPECT_EQ(sim.pair_contact_count(), 1u);
      fy.push_back(sim.particles().force(sim.index_of(1)).y);
    }
    if (periodic_box) {
      EXPECT_LT(sim.particles().z[sim.index_of(0)], 0.01);  // both wrapped by now
      EXPECT_LT(sim.particles().z[sim.index_of(1)], 0.1);
    }
    return fy;
  };
  const auto open = run(false), wrapped = run(true);
  for (std::size_t k = 0; k < open.size(); ++k) {
    EXPECT_LT(open[k], 0.0);  // the spring holds the sheared sphere back
    EXPECT_LT(rel(open[k], wrapped[k]), 1e-9) << k << ": " << open[k] << " vs " << wrapped[k];
  }
}

// Checkpoint of a periodic run: resumed, it continues byte for byte; a state of a periodic
// run does not restore into a non-periodic set-up.
TEST(PeriodicZ, ResumedPeriodicRunIsBitIdenticalToAnUninterruptedOne) {
  auto make = [](bool particles, bool is_periodic) {
    SimulationSettings s;
    s.model.rolling = "epsd";
    s.reorder_every = 2;
    if (is_periodic) s.periodic_z = {true, -0.15, 0.15};
    auto sim = std::make_unique<Simulation>(s, table1(pair(0.5, 0.5, 0.05)));
    const auto motion = std::make_shared<DrumMotion>();  // driven by the hook
    sim->add_wall(std::make_unique<CylinderWall>(0.5, kLiner, motion));
    sim->set_pre_force_hook(
        [motion](Simulation&, double t) { motion->set_speed(t < 0.02 ? 0.0 : 4.0); }, false);
    if (particles) add_ore_lattice(*sim, 1.0);
    return sim;
  };
  const std::uint64_t n1 = 1500, n2 = 1500;
  auto whole = make(true, true);
  whole->step(n1 + n2);
  auto first = make(true, true);
  first->step(n1);
  const std::string bytes = checkpoint_bytes(*first);
  auto resumed = make(false, true);
  resumed->restore_state(sagmill::io::CheckpointFile::parse(bytes, "test"));
  resumed->step(n2);
  expect_same_particle_bytes(whole->particles(), resumed->particles());
  EXPECT_EQ(std::memcmp(&whole->wall_load(0), &resumed->wall_load(0), sizeof(WallLoad)), 0);
  EXPECT_EQ(whole->neighbor_rebuilds(), resumed->neighbor_rebuilds());
  EXPECT_GT(whole->neighbor_rebuilds(), 3u);
  EXPECT_GT(whole->contact_count(), 100u);
  // Every particle drifted ~0.5 m along z in a 0.3 m period: the run really wrapped.
  const double* ref = whole->neighbor_list().reference_z();
  for (std::size_t i = 0; i < whole->particles().size(); ++i) {
    EXPECT_GE(ref[i], -0.15);
    EXPECT_LT(ref[i], 0.15);
  }
  auto open = make(false, false);
  try {
    open->restore_state(sagmill::io::CheckpointFile::parse(bytes, "test"));
    FAIL() << "restored a periodic state into an open set-up";
  } catch (const sagmill::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("periodic_z"), std::string::npos) << e.what();
  }
}

TEST(PeriodicZ, BadSettingsAreRefusedWithClearErrors) {
  auto error_of = [](const PeriodicZ& pz, bool init) -> std::string {
    try {
      SimulationSettings s = no_gravity();
      s.periodic_z = pz;
      Simulation sim(s, table1(pair(0.5, 0.5)));
      sim.add_particle({{0, 0, 0.05}, {}, {}, 0.0375, kOre});
      if (init) sim.initialize();
    } catch (const sagmill::InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string swapped = error_of({true, 1.0, 0.0}, false);
  EXPECT_NE(swapped.find("periodic_z"), std::string::npos) << swapped;
  EXPECT_NE(swapped.find("hi must exceed lo"), std::string::npos) << swapped;
  EXPECT_NE(error_of({true, 0.5, 0.5}, false).find("hi must exceed lo"), std::string::npos);
  const std::string nan = error_of({true, 0.0, std::nan("")}, false);
  EXPECT_NE(nan.find("finite"), std::string::npos) << nan;
  EXPECT_NE(error_of({true, -INFINITY, 1.0}, false).find("finite"), std::string::npos);
  // 3 cells of 2 r + skin = 0.075 + 0.0075 m need a period of 0.2475 m.
  const std::string short_box = error_of({true, 0.0, 0.2}, true);
  EXPECT_NE(short_box.find("at least 3 neighbour-grid cells"), std::string::npos) << short_box;
  EXPECT_NE(short_box.find("0.2475"), std::string::npos) << short_box;
  EXPECT_EQ(error_of({true, 0.0, 0.25}, true), "");
  EXPECT_EQ(error_of({false, 1.0, 0.0}, true), "");  // ignored when off
}

}  // namespace
