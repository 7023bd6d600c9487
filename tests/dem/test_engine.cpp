// The engine's machinery: time step rules, instability diagnosis, broad phase,
// history across reordering, walls and their loads, thread-count independence.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <set>

#include "dem_test_setup.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/drum/cylinder_wall.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/time_step.hpp"
#include "sagmill/dem/engine/walls.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;
using sagmill::InputError;
using sagmill::SimulationError;

TEST(TimeStep, RayleighTimeFormula) {
  // T_R = π R √(ρ/G) / (0.1631 ν + 0.8766) for Table 1 ore, R = 37.5 mm.
  const double tr = rayleigh_time(0.0375, 2678, 2.3e7, 0.3);
  EXPECT_NEAR(tr, M_PI * 0.0375 * std::sqrt(2678 / 2.3e7) / (0.1631 * 0.3 + 0.8766), 1e-18);
  EXPECT_NEAR(tr, 1.3735e-3, 1e-6);
  EXPECT_THROW(rayleigh_time(0.01, 2678, -1.0, 0.3), InputError);
}

TEST(TimeStep, DefaultIsTwentyPercentOfSmallestStiffest) {
  Simulation sim(SimulationSettings{}, table1(pair(0.5, 0.5)));
  sim.add_particle({{0, 0, 0}, {}, {}, 0.0375, kOre});
  sim.add_particle({{1, 0, 0}, {}, {}, 0.05, kSteel});
  sim.add_particle({{2, 0, 0}, {}, {}, 0.02, kOre});
  sim.initialize();
  EXPECT_DOUBLE_EQ(sim.rayleigh_time(), rayleigh_time(0.05, 7850, 1e10, 0.3));
  EXPECT_DOUBLE_EQ(sim.time_step(), 0.2 * sim.rayleigh_time());
}

TEST(TimeStep, LargerStepIsRefusedWithTheLimitUnlessForced) {
  SimulationSettings s;
  s.time_step = 1e-3;
  Simulation sim(s, table1(pair(0.5, 0.5)));
  sim.add_particle({{0, 0, 0}, {}, {}, 0.0375, kOre});
  const double limit = 0.2 * rayleigh_time(0.0375, 2678, 2.3e7, 0.3);
  try {
    sim.initialize();
    FAIL() << "accepted an unstable step";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("stability limit"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(limit).substr(0, 6)), std::string::npos) << msg;
    EXPECT_NE(msg.find("force_time_step"), std::string::npos) << msg;
  }
  s.force_time_step = true;
  Simulation forced(s, table1(pair(0.5, 0.5)));
  forced.add_particle({{0, 0, 0}, {}, {}, 0.0375, kOre});
  EXPECT_NO_THROW(forced.initialize());
  EXPECT_EQ(forced.time_step(), 1e-3);
}

TEST(Settings, BadValuesAreRejected) {
  SimulationSettings s;
  s.max_overlap_fraction = 0.0;
  EXPECT_THROW(Simulation sim(s), InputError);
  s = {};
  s.rayleigh_fraction = 1.5;
  EXPECT_THROW(Simulation sim(s), InputError);
  s = {};
  s.model.damping = "viscous";
  EXPECT_THROW(Simulation sim(s), InputError);
  Simulation sim(SimulationSettings{}, table1(pair(0.5, 0.5)));
  EXPECT_THROW(sim.add_particle({{0, 0, 0}, {}, {}, -0.01, kOre}), InputError);
  EXPECT_THROW(sim.add_particle({{0, 0, 0}, {}, {}, 0.01, 7}), InputError);
}

TEST(Settings, ReadFromConfig) {
  const auto cfg = sagmill::io::Config::parse(
      "[dem]\ntime_step_s = 1e-5\nskin_fraction = 0.2\nreorder_every = 3\n"
      "gravity_m_s2 = [0.0, -9.8, 0.0]\n[dem.model]\nrolling = \"epsd\"\n",
      "engine.toml");
  const SimulationSettings s = read_simulation_settings(cfg.root().section("dem"));
  cfg.reject_unknown_keys();
  EXPECT_EQ(s.time_step, 1e-5);
  EXPECT_EQ(s.skin_fraction, 0.2);
  EXPECT_EQ(s.reorder_every, 3);
  EXPECT_EQ(s.gravity.y, -9.8);
  EXPECT_EQ(s.model.rolling, "epsd");
  const auto bad = sagmill::io::Config::parse("[dem.model]\nrolling = \"sticky\"\n", "b.toml");
  EXPECT_THROW(read_simulation_settings(bad.root().section("dem")), InputError);
}

TEST(Instability, RunawayOverlapNamesParticlePlaceAndTime) {
  SimulationSettings s = no_gravity();
  s.time_step = 5e-3;  // far beyond the limit
  s.force_time_step = true;
  Simulation sim(s, table1(pair(0.5, 0.5)));
  sim.add_particle({{0, 0, 0}, {}, {}, 0.0375, kOre});
  sim.add_particle({{0.0751, 0, 0}, {-5.0, 0, 0}, {}, 0.0375, kOre});
  try {
    sim.step(50);
    FAIL() << "no instability reported";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("particle id 0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("overlap"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step "), std::string::npos) << msg;
    EXPECT_NE(msg.find("time "), std::string::npos) << msg;
    EXPECT_NE(msg.find(" at ("), std::string::npos) << msg;
  }
}

TEST(Instability, NonFiniteStateIsReported) {
  Simulation sim(no_gravity(), table1(pair(0.5, 0.5)));
  const auto a = sim.add_particle({{0, 0, 0}, {}, {}, 0.0375, kOre});
  sim.add_particle({{1, 0, 0}, {}, {}, 0.0375, kOre});
  sim.step(1);
  sim.set_particle_state(a, {0, 0, 0}, {std::nan(""), 0, 0}, {});
  try {
    sim.step(1);
    FAIL() << "NaN not reported";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("particle id 0"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    FAIL() << "wrong error type: " << e.what();
  }
}

// Every pair within r_i + r_j + skin listed exactly once, at the smaller stable id.
TEST(NeighborList, MatchesBruteForce) {
  ParticleData p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::uint64_t i = 0; i < 3000; ++i) {
    p.push_back({u(rng), u(rng) * 0.5, u(rng) * 2.0}, {}, {}, 0.01 + 0.02 * u(rng), 1.0, 1.0, 0, i);
  }
  NeighborList nl;
  std::vector<std::uint32_t> order;
  const double skin = 0.005;
  for (const bool reorder : {false, true}) {
    nl.build(p, skin, reorder, order);
    EXPECT_EQ(order.empty(), !reorder);
    std::set<std::pair<std::uint64_t, std::uint64_t>> listed, expected;
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::uint64_t last = 0;
      for (auto s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
        const auto j = nl.neighbors()[s];
        EXPECT_GT(p.id[j], p.id[i]);
        if (s > nl.offsets()[i]) {
          EXPECT_GT(p.id[j], last);  // sorted by partner id
        }
        last = p.id[j];
        listed.insert({p.id[i], p.id[j]});
      }
      for (std::size_t j = 0; j < p.size(); ++j) {
        const double cut = p.radius[i] + p.radius[j] + skin;
        if (p.id[j] > p.id[i] && norm2(p.position(i) - p.position(j)) < cut * cut) {
          expected.insert({p.id[i], p.id[j]});
        }
      }
    }
    EXPECT_EQ(listed, expected);
    EXPECT_GT(expected.size(), 1000u);
    // The transposed index of the pairs across reaction blocks: each such slot has its own
    // record, inside its partner's range, and a partner's records follow slot order.
    ASSERT_EQ(nl.partner_offsets().size(), p.size() + 1);
    const std::size_t cross = nl.partner_offsets().back();
    ASSERT_EQ(nl.reaction().size(), cross);
    std::vector<std::int64_t> slot_of(cross, -1);
    std::size_t across = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (auto s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
        const auto j = nl.neighbors()[s];
        if (NeighborList::same_block(i, j)) continue;
        ++across;
        const auto k = nl.reaction_index()[s];
        ASSERT_GE(k, nl.partner_offsets()[j]);
        ASSERT_LT(k, nl.partner_offsets()[j + 1]);
        ASSERT_EQ(slot_of[k], -1) << "two slots share record " << k;
        slot_of[k] = s;
      }
    }
    EXPECT_EQ(across, cross);
    EXPECT_GT(cross, 10u);  // (three blocks of 1024: the test must see some)
    for (std::size_t j = 0; j < p.size(); ++j) {
      for (auto k = nl.partner_offsets()[j] + 1; k < nl.partner_offsets()[j + 1]; ++k)
        EXPECT_LT(slot_of[k - 1], slot_of[k]);
    }
  }
}

// A particle flung absurdly far (fuzz_checkpoint's first finding: 2.7e142 m after a
// crafted force) made the cell count per axis a double beyond a long, whose conversion is
// undefined (in practice a negative count): the count is capped before the conversion and
// the grid coarsens as for any sparse cloud; spread beyond what a double holds is a
// SimulationError.
TEST(NeighborList, ParticlesFarApartStillGetAGridAndTheirPairs) {
  for (const double far : {1e18, 1e140, 1e300}) {
    SCOPED_TRACE(far);
    ParticleData p;
    p.push_back({0.0, 0.0, 0.0}, {}, {}, 0.02, 1.0, 1.0, 0, 0);
    p.push_back({0.03, 0.0, 0.0}, {}, {}, 0.02, 1.0, 1.0, 0, 1);
    p.push_back({far, -far, 0.5 * far}, {}, {}, 0.02, 1.0, 1.0, 0, 2);
    NeighborList nl;
    std::vector<std::uint32_t> order;
    nl.build(p, 0.005, false, order);
    ASSERT_EQ(nl.pair_count(), 1u);
    EXPECT_EQ(nl.neighbors()[0], 1u);
  }
  ParticleData p;
  p.push_back({-1e308, 0.0, 0.0}, {}, {}, 0.02, 1.0, 1.0, 0, 0);
  p.push_back({1e308, 0.0, 0.0}, {}, {}, 0.02, 1.0, 1.0, 0, 1);
  NeighborList nl;
  std::vector<std::uint32_t> order;
  EXPECT_THROW(nl.build(p, 0.005, false, order), SimulationError);
}

// Histories keyed by stable ids survive a rebuild with reordering.
TEST(NeighborList, HistoryFollowsStableIdsAcrossReorder) {
  ParticleData p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::uint64_t i = 0; i < 2000; ++i) {
    p.push_back({u(rng), u(rng), u(rng)}, {}, {}, 0.02, 1.0, 1.0, 0, i);
  }
  NeighborList nl;
  nl.set_rolling_history(true);
  std::vector<std::uint32_t> order;
  nl.build(p, 0.01, false, order);
  auto tag = [](std::uint64_t a, std::uint64_t b) { return static_cast<double>(a * 10007 + b); };
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (auto s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
      nl.shear_data()[s].v[0] = tag(p.id[i], p.id[nl.neighbors()[s]]);
      nl.roll_data()[s].v[2] = -1.0;
    }
  }
  const std::size_t pairs = nl.pair_count();
  nl.build(p, 0.01, true, order);
  ASSERT_EQ(nl.pair_count(), pairs);
  bool moved = false;
  for (std::size_t k = 0; k < order.size(); ++k)
    moved |= order[k] != k;
  EXPECT_TRUE(moved);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (auto s = nl.offsets()[i]; s < nl.offsets()[i + 1]; ++s) {
      EXPECT_EQ(nl.shear()[s].v[0], tag(p.id[i], p.id[nl.neighbors()[s]]));
      EXPECT_EQ(nl.roll()[s].v[2], -1.0);
    }
  }
}

// A sheared, sticking pair: its tangential force is the same with and without
// reordering and rebuilding at every step, and it is not zero (history was kept).
TEST(Simulation, TangentialHistorySurvivesRebuildAndReorder) {
  auto run = [](bool churn) {
    SimulationSettings s = no_gravity();
    s.reorder_every = churn ? 1 : 0;
    Simulation sim(s, table1(pair(0.5, 0.8)));
    sim.add_particle({{0.0, 0, 0}, {}, {}, 0.0375, kOre});
    sim.add_particle({{0.0748, 0, 0}, {0, 0.002, 0}, {}, 0.0375, kOre});
    sim.add_particle({{5.0, 0, 0}, {}, {}, 0.0375, kOre});
    // Four steps: a fifth of the tangential oscillation period, so the spring is loaded.
    for (int k = 0; k < 4; ++k) {
      if (churn) sim.request_rebuild();
      sim.step();
      EXPECT_EQ(sim.pair_contact_count(), 1u);
    }
    EXPECT_EQ(sim.neighbor_rebuilds() > 3, churn);
    return sim.particles().force(sim.index_of(1)).y;
  };
  const double steady = run(false), churned = run(true);
  EXPECT_LT(steady, 0.0);  // the spring holds the sheared sphere back
  EXPECT_EQ(steady, churned);
}

// Adding a particle between steps re-initialises the run but keeps the pair history.
// Elastic (e = 1): the re-evaluated forces see the synchronised velocity, which would
// change a dashpot force.
TEST(Simulation, TangentialHistorySurvivesAddingParticles) {
  auto run = [](bool add) {
    Simulation sim(no_gravity(), table1(pair(1.0, 0.8)));
    sim.add_particle({{0.0, 0, 0}, {}, {}, 0.0375, kOre});
    sim.add_particle({{0.0748, 0, 0}, {0, 0.002, 0}, {}, 0.0375, kOre});
    sim.step(2);
    if (add) sim.add_particle({{5.0, 0, 0}, {}, {}, 0.0375, kOre});
    sim.step(2);
    return sim.particles().force(sim.index_of(1)).y;
  };
  const double plain = run(false), added = run(true);
  EXPECT_LT(plain, 0.0);
  EXPECT_NEAR(added / plain, 1.0, 1e-9);
}

// The hook contract: inside step(n) a hook registered with reads_particles = false runs
// while the particle arrays lag the engine's packed state, so reading them there is an
// error, not a stale value; the count is always there. A hook that reads sees each step's
// positions, and an error thrown out of a step leaves a synchronised state.
TEST(Simulation, HookThatPromisedNotToReadParticlesGetsAnErrorIfItDoes) {
  Simulation sim(no_gravity(), table1(pair(0.5, 0.8)));
  sim.add_particle({{0.0, 0, 0}, {0.1, 0, 0}, {}, 0.0375, kOre});
  sim.add_particle({{1.0, 0, 0}, {}, {}, 0.0375, kOre});
  std::size_t counted = 0;
  sim.set_pre_force_hook([&](Simulation& s, double) { counted = s.particle_count(); }, false);
  sim.step(3);
  EXPECT_EQ(counted, 2u);
  sim.set_pre_force_hook([&](Simulation& s, double) { (void)s.particles(); }, false);
  EXPECT_THROW(sim.step(3), SimulationError);
  EXPECT_NO_THROW((void)sim.particles());
  std::vector<double> seen;
  sim.set_pre_force_hook(
      [&](Simulation& s, double) { seen.push_back(s.particles().x[s.index_of(0)]); });
  sim.step(3);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_LT(seen[0], seen[1]);
  EXPECT_LT(seen[1], seen[2]);
  EXPECT_EQ(seen[2], sim.particles().x[sim.index_of(0)]);
}

TEST(Walls, RestingSphereLoadsThePlaneWithItsWeight) {
  Simulation sim(SimulationSettings{}, table1(pair(0.3, 0.5)));
  const double r = 0.05;
  sim.add_particle({{0.3, r, -0.2}, {}, {}, r, kSteel});
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 1, 0}, kLiner));
  sim.initialize();
  sim.step(static_cast<std::uint64_t>(0.5 / sim.time_step()) + 1);
  const double m = sim.particles().mass[0];
  const WallLoad& l = sim.wall_load(0);
  EXPECT_EQ(l.contacts, 1u);
  EXPECT_NEAR(l.force.y / (-m * sagmill::analytic::kStandardGravity), 1.0, 1e-3);
  EXPECT_NEAR(l.torque.z / (0.3 * l.force.y), 1.0, 1e-3);  // r × F about the origin
  EXPECT_NEAR(l.torque.x / (0.2 * l.force.y), 1.0, 1e-3);
  EXPECT_EQ(l.power, 0.0);
}

TEST(Walls, ContactCountsTellPairsFromWallContacts) {
  // A on the plane, B on A, C alone: after one force pass A has a pair and a wall contact,
  // B a pair, C nothing.
  Simulation sim(no_gravity(), table1(pair(0.3, 0.5)));
  const double r = 0.05, overlap = 1e-3;
  const auto a = sim.add_particle({{0.0, r - overlap, 0.0}, {}, {}, r, kSteel});
  const auto b = sim.add_particle({{0.0, 3.0 * r - 2.0 * overlap, 0.0}, {}, {}, r, kSteel});
  const auto c = sim.add_particle({{1.0, 0.5, 0.0}, {}, {}, r, kSteel});
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 1, 0}, kLiner));
  sim.initialize();
  sim.step(1);
  std::vector<std::uint32_t> all, pairs;
  sim.particle_contact_counts(all);
  sim.particle_pair_contact_counts(pairs);
  ASSERT_EQ(all.size(), 3u);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[sim.index_of(a)], 1u);
  EXPECT_EQ(pairs[sim.index_of(b)], 1u);
  EXPECT_EQ(pairs[sim.index_of(c)], 0u);
  EXPECT_EQ(all[sim.index_of(a)], 2u);
  EXPECT_EQ(all[sim.index_of(b)], 1u);
  EXPECT_EQ(all[sim.index_of(c)], 0u);
}

TEST(Walls, CylinderInnerSideAndRotation) {
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::ramp(0.0, 2.0, 0.0, 1.0));
  CylinderWall c(1.0, 0, motion, -0.5, 0.5);
  motion->advance_to(0.75);  // ω = 2 t
  EXPECT_EQ(c.motion().omega(), 1.5);
  std::vector<WallContact> out;
  c.find_contacts(0, {0.0, -0.97, 0.0}, 0.05, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].overlap, 0.02, 1e-12);
  EXPECT_NEAR(out[0].normal.y, 1.0, 1e-15);  // toward the axis
  EXPECT_NEAR(out[0].point.y, -1.0, 1e-15);
  EXPECT_NEAR(out[0].wall_velocity.x, 1.5, 1e-15);  // ω ẑ × r at the bottom: +x
  out.clear();
  c.find_contacts(0, {0.0, -0.97, 0.7}, 0.05, out);  // beyond the shell's end
  c.find_contacts(0, {0.0, 0.5, 0.0}, 0.05, out);    // well inside
  EXPECT_TRUE(out.empty());
  EXPECT_THROW(CylinderWall(1.0, 0, nullptr), sagmill::InputError);
}

// The drum's end plates turn with the same motion as its shell: one DrumMotion, read by
// both, and a new speed reaches both at once.
TEST(Walls, EndPlatesTurnWithTheShellsMotion) {
  const auto motion = std::make_shared<DrumMotion>();
  CylinderWall shell(1.0, 0, motion, 0.0, 0.4);
  EndPlate near_end(0.0, 1.0, 1.0, 0, motion), far_end(0.4, -1.0, 1.0, 0, motion);
  motion->set_speed(2.0);
  std::vector<WallContact> out;
  shell.find_contacts(0, {0.0, -0.97, 0.2}, 0.05, out);
  near_end.find_contacts(0, {0.3, -0.5, 0.04}, 0.05, out);
  far_end.find_contacts(0, {0.3, -0.5, 0.37}, 0.05, out);
  near_end.find_contacts(0, {0.3, -0.5, 0.2}, 0.05, out);  // far from either plate
  far_end.find_contacts(0, {1.2, 0.0, 0.37}, 0.05, out);   // beyond the plate's rim
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[1].overlap, 0.01, 1e-12);
  EXPECT_EQ(out[1].normal, (Vec3{0.0, 0.0, 1.0}));
  EXPECT_EQ(out[2].normal, (Vec3{0.0, 0.0, -1.0}));
  for (const WallContact& w : out) {
    EXPECT_EQ(w.wall_velocity, motion->wall_velocity(w.point));
    EXPECT_EQ(w.wall_angular_velocity, (Vec3{0.0, 0.0, 2.0}));
  }
  EXPECT_EQ(out[1].wall_velocity, (Vec3{1.0, 0.6, 0.0}));  // 2 ẑ × (0.3, −0.5)
}

// A drum turning counter-clockwise drags a resting charge up its rising (+x) side:
// the wall does positive work and the drive torque (minus the wall's) is positive.
TEST(Walls, RotatingDrumDrawsPower) {
  SimulationSettings s;
  Simulation sim(s, table1(pair(0.5, 0.5, 0.05)));
  const auto motion = std::make_shared<DrumMotion>();  // driven from the hook
  sim.add_wall(std::make_unique<CylinderWall>(0.5, kLiner, motion, -0.05, 0.05));
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, -0.05}, Vec3{0, 0, 1}, kLiner));
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0.05}, Vec3{0, 0, -1}, kLiner));
  for (int k = 0; k < 8; ++k) {
    const double a = -M_PI / 2 + (k - 3.5) * 0.2;
    sim.add_particle({{0.45 * std::cos(a), 0.45 * std::sin(a), 0}, {}, {}, 0.0375, kOre});
  }
  double seen_t = -1.0;
  sim.set_pre_force_hook([&](Simulation&, double t) {
    seen_t = t;
    motion->set_speed(t < 0.2 ? 0.0 : 3.0);
  });
  sim.initialize();
  sim.step(static_cast<std::uint64_t>(0.6 / sim.time_step()));
  EXPECT_DOUBLE_EQ(seen_t, sim.time());
  EXPECT_GT(sim.wall_load(0).power, 0.0);
  EXPECT_LT(sim.wall_load(0).torque.z, 0.0);
  EXPECT_GT(sim.wall_load(0).contacts, 0u);
}

// The per-pass timings add up to no more than the time the steps took (a pass booked twice,
// or bookkeeping gone negative, breaks this), and the passes that ran show time.
TEST(PhaseTimes, PassesAddUpToTheTimeTheStepsTook) {
  SimulationSettings s;
  Simulation sim(s, table1(pair(0.5, 0.5, 0.05)));
  const auto motion = std::make_shared<DrumMotion>();
  sim.add_wall(std::make_unique<CylinderWall>(0.5, kLiner, motion, -0.05, 0.05));
  for (int k = 0; k < 8; ++k) {
    const double a = -M_PI / 2 + (k - 3.5) * 0.2;
    sim.add_particle({{0.45 * std::cos(a), 0.45 * std::sin(a), 0}, {}, {}, 0.0375, kOre});
  }
  sim.set_pre_force_hook([&](Simulation&, double) { motion->set_speed(3.0); });
  sim.initialize();
  const PhaseTimes before = sim.phase_times();
  const double t0 = omp_get_wtime();
  sim.step(2000);
  const double elapsed = omp_get_wtime() - t0;
  const PhaseTimes& pt = sim.phase_times();
  for (const double v :
       {pt.kick_drift_s, pt.rebuild_s, pt.pair_s, pt.wall_s, pt.bookkeeping_s, pt.hook_s}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0);
  }
  EXPECT_GT(pt.pair_s - before.pair_s, 0.0);
  EXPECT_GT(pt.wall_s - before.wall_s, 0.0);
  EXPECT_GT(pt.hook_s, 0.0);
  // The rebuild's parts are within it.
  EXPECT_GE(pt.rebuild_list_s, 0.0);
  EXPECT_GE(pt.rebuild_walls_s, 0.0);
  EXPECT_LE(pt.rebuild_list_s + pt.rebuild_walls_s, pt.rebuild_s);
  EXPECT_LE(pt.total_s() - before.total_s(), elapsed);
  EXPECT_GT(pt.total_s() - before.total_s(), 0.5 * elapsed);
}

// Rolling resistance resists the sphere's spin relative to the wall: a sphere turning
// rigidly with the drum (no slip, same angular velocity) feels none, however fast the drum
// turns; spinning at rest inside a still drum it feels mu_r R F_n against its spin.
TEST(Walls, RollingResistanceActsOnSpinRelativeToTurningWall) {
  const double omega = 2.0, radius = 0.05, shell = 0.5, overlap = 1e-3;
  const double rho = shell - radius + overlap;  // centre's distance from the axis
  const double arm = radius - overlap;          // centre to contact point
  // Sphere at the bottom of the shell with the given spin about the axis and a velocity
  // chosen so that its contact point moves with the wall (no slip, no tangential force).
  auto torque_on_sphere = [&](double wall_omega, double sphere_omega, double* normal_force) {
    Simulation sim(no_gravity("cdt"), table1(pair(0.5, 0.5, 0.05)));
    const auto motion = std::make_shared<DrumMotion>();
    motion->set_speed(wall_omega);
    sim.add_wall(std::make_unique<CylinderWall>(shell, kLiner, motion));
    const double vx = wall_omega * shell - sphere_omega * arm;
    sim.add_particle({{0.0, -rho, 0.0}, {vx, 0.0, 0.0}, {0.0, 0.0, sphere_omega}, radius, kOre});
    sim.initialize();
    *normal_force = std::abs(sim.particles().fy[0]);
    return sim.particles().tz[0];
  };
  double fn = 0.0;
  const double co_rotating = torque_on_sphere(omega, omega, &fn);
  ASSERT_GT(fn, 0.0);
  const double resisted = 0.05 * radius * fn;  // mu_r R* F_n, R* = R for a wall
  EXPECT_LT(std::abs(co_rotating), 1e-12 * resisted);
  // Rolling without slip inside a still drum: the full resistance against the spin.
  const double rolling = torque_on_sphere(0.0, omega, &fn);
  EXPECT_NEAR(rolling, -0.05 * radius * fn, 1e-9 * resisted);
}

// Same input, 1 and 2 threads: every byte of the state equal.
TEST(Determinism, BitIdenticalForOneAndTwoThreads) {
  auto run = [](int threads, const std::string& rolling) {
    omp_set_num_threads(threads);
    SimulationSettings s;
    s.model.rolling = rolling;
    s.reorder_every = 2;
    auto sim = std::make_unique<Simulation>(s, table1(pair(0.5, 0.5, 0.05)));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // 13³ = 2197 spheres: above kSerialBelow, so the loops really run on two threads.
    for (int i = 0; i < 13; ++i) {
      for (int j = 0; j < 13; ++j) {
        for (int k = 0; k < 13; ++k) {
          sim->add_particle({{0.062 * (i - 6), 0.062 * (j - 6), 0.062 * (k - 6)},
                             {u(rng), u(rng), u(rng)},
                             {},
                             0.03 + 0.002 * u(rng),
                             k % 5 == 0 ? kSteel : kOre});
        }
      }
    }
    sim->add_wall(
        std::make_unique<BoxWall>(Vec3{-0.406, -0.406, -0.406}, Vec3{0.406, 1.0, 0.406}, kLiner));
    sim->add_wall(std::make_unique<CylinderWall>(0.558, kLiner, std::make_shared<DrumMotion>()));
    EXPECT_GT(sim->particles().size(), kSerialBelow);
    sim->step(300);
    EXPECT_GT(sim->neighbor_rebuilds(), 2u);
    EXPECT_GT(sim->reorders(), 1u);
    return sim;
  };
  for (const char* rolling : {"cdt", "epsd"}) {
    const auto one = run(1, rolling);
    const auto two = run(2, rolling);
    omp_set_num_threads(omp_get_num_procs());
    expect_same_particle_bytes(one->particles(), two->particles(), rolling);
    EXPECT_EQ(std::memcmp(&one->wall_load(0), &two->wall_load(0), sizeof(WallLoad)), 0);
    EXPECT_EQ(one->kinetic_energy(), two->kinetic_energy());
    EXPECT_GT(one->contact_count(), 1000u);
  }
}

// Several reaction blocks with contacts within and across them, run on 1, 2 and 3 threads:
// the thread split differs each time, so a block split between threads (or a sum whose
// order followed the threads) would change the bits.
TEST(Determinism, ReactionBlocksGiveTheSameBitsForAnyThreadCount) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    SimulationSettings s;
    s.reorder_every = 2;
    auto sim = std::make_unique<Simulation>(s, table1(pair(0.5, 0.5, 0.05)));
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    constexpr int kSide = 18;  // 5832 spheres: 6 blocks of NeighborList::kReactionBlock
    for (int i = 0; i < kSide; ++i) {
      for (int j = 0; j < kSide; ++j) {
        for (int k = 0; k < kSide; ++k) {
          sim->add_particle({{0.062 * (i - 8.5), 0.062 * (j - 8.5), 0.062 * (k - 8.5)},
                             {u(rng), u(rng), u(rng)},
                             {u(rng), u(rng), u(rng)},
                             0.03 + 0.002 * u(rng),
                             kOre});
        }
      }
    }
    sim->add_wall(
        std::make_unique<BoxWall>(Vec3{-0.56, -0.56, -0.56}, Vec3{0.56, 1.0, 0.56}, kLiner));
    sim->step(200);
    EXPECT_GT(sim->reorders(), 1u);
    return sim;
  };
  const auto one = run(1);
  const auto& nl = one->neighbor_list();
  ASSERT_GT(one->particles().size(), 4 * NeighborList::kReactionBlock);
  const std::size_t across = nl.partner_offsets().back();
  EXPECT_GT(across, nl.pair_count() / 20);  // pairs across blocks ...
  EXPECT_LT(across, nl.pair_count() / 2);   // ... and within them
  EXPECT_GT(one->contact_count(), 2000u);
  for (const int threads : {2, 3}) {
    const auto other = run(threads);
    expect_same_particle_bytes(one->particles(), other->particles(),
                               std::to_string(threads) + " threads");
    EXPECT_EQ(one->kinetic_energy(), other->kinetic_energy());
  }
  omp_set_num_threads(omp_get_num_procs());
}

}  // namespace
