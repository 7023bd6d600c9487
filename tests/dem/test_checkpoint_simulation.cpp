// Engine checkpoints: a run stopped, saved, restored into a fresh engine and continued is
// byte for byte the run that was never stopped; damaged or foreign states are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>

#include "dem_test_setup.hpp"
#include "sagmill/dem/drum/cylinder_wall.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;

// A short rotating drum (analytic cylinder and two end planes) with a tumbling charge of
// 300 ore spheres; the drum spins up at t = 0.02 s.
std::unique_ptr<Simulation> drum(const std::string& rolling, bool particles) {
  SimulationSettings s;
  s.model.rolling = rolling;
  s.reorder_every = 2;
  auto sim = std::make_unique<Simulation>(s, table1(pair(0.5, 0.5, 0.05)));
  const auto motion = std::make_shared<DrumMotion>();  // driven by the hook
  sim->add_wall(std::make_unique<CylinderWall>(0.5, kLiner, motion, -0.15, 0.15));
  sim->set_pre_force_hook(
      [motion](Simulation&, double t) { motion->set_speed(t < 0.02 ? 0.0 : 4.0); }, false);
  sim->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, -0.15}, Vec3{0, 0, 1}, kLiner));
  sim->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0.15}, Vec3{0, 0, -1}, kLiner));
  if (particles) {
    add_ore_lattice(*sim);
  }
  return sim;
}

void expect_same_state(const Simulation& a, const Simulation& b) {
  expect_same_particle_bytes(a.particles(), b.particles());
  for (std::size_t w = 0; w < a.wall_count(); ++w) {
    EXPECT_EQ(std::memcmp(&a.wall_load(w), &b.wall_load(w), sizeof(WallLoad)), 0) << w;
  }
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_EQ(a.neighbor_rebuilds(), b.neighbor_rebuilds());
  EXPECT_EQ(a.reorders(), b.reorders());
  EXPECT_EQ(a.contact_count(), b.contact_count());
}

TEST(Checkpoint, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
  for (const char* rolling : {"cdt", "epsd"}) {
    SCOPED_TRACE(rolling);
    const std::uint64_t n1 = 2500, n2 = 2500;
    auto whole = drum(rolling, true);
    whole->step(n1 + n2);

    auto first = drum(rolling, true);
    first->step(n1);
    const std::string bytes = checkpoint_bytes(*first);
    first.reset();

    auto resumed = drum(rolling, false);
    resumed->restore_state(sagmill::io::CheckpointFile::parse(bytes, "test"));
    resumed->step(n2);
    // The stop must have fallen in the middle of real work: contacts, rebuilds, reorders.
    EXPECT_GT(whole->contact_count(), 200u);
    EXPECT_GT(whole->neighbor_rebuilds(), 3u);
    EXPECT_GT(whole->reorders(), 1u);
    EXPECT_GT(std::abs(whole->wall_load(0).torque.z), 0.0);
    expect_same_state(*whole, *resumed);
  }
}

TEST(Checkpoint, ACorruptOrForeignStateIsRefused) {
  auto sim = drum("cdt", true);
  sim->step(50);
  const std::string bytes = checkpoint_bytes(*sim);
  std::string bad = bytes;
  bad[bad.size() / 2] ^= 0x5a;
  EXPECT_THROW(sagmill::io::CheckpointFile::parse(bad, "test"), sagmill::InputError);
  EXPECT_THROW(sagmill::io::CheckpointFile::parse(bytes.substr(0, bytes.size() - 9), "test"),
               sagmill::InputError);
  // A state of another set-up (EPSD instead of CDT) is refused by name.
  auto other = drum("epsd", false);
  try {
    other->restore_state(sagmill::io::CheckpointFile::parse(bytes, "test"));
    FAIL() << "restored a state of another set-up";
  } catch (const sagmill::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different engine set-up"), std::string::npos) << e.what();
  }
  // And a container that holds no engine state names the missing section.
  sagmill::io::CheckpointFile empty;
  empty.put_u64("something.else", 1);
  auto fresh = drum("cdt", false);
  EXPECT_THROW(fresh->restore_state(empty), sagmill::InputError);
}

}  // namespace
