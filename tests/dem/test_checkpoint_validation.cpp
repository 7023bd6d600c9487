// Issue 18, defect 3: a checkpoint is untrusted input. Each test crafts a checkpoint of a
// small turning mill with one bad field and a valid checksum (the container is serialised
// again), and expects an InputError naming the file, the section, the value and the bound;
// the run it was restored into is left as it was (not filled, no particles) and still takes
// the good checkpoint afterwards. Before the checks, these crashed (non-monotonic offsets,
// an offset past the end, a partner index >= N: SIGSEGV in the reaction-index build), ran
// out of memory (a huge series or particle count: std::bad_alloc) or were accepted
// (negative radii, particles 1e6 m away, a negative or NaN time).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mill_test_util.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

constexpr const char* kSource = "crafted.sgck";

std::string num(double v) {
  return io::format_double(v);
}

RunProtocol protocol() {
  RunProtocol p;
  p.max_time_s = 1.2;
  p.average_s = 0.5;
  p.sample_interval_s = 0.01;
  p.steady.window_s = 0.2;
  p.steady.windows = 3;
  p.steady.relative_tolerance = 0.15;
  return p;
}

MillSpec mill_spec() {
  MillSpec s = test::small_mill(120);
  s.speed = OmegaSchedule::constant(3.5);
  return s;
}

std::unique_ptr<MillRun> fresh_run() {
  return std::make_unique<MillRun>(mill_spec(), ProbeSettings{}, protocol());
}

// The checkpoint of the mill after its fill and 12 samples (once for all tests).
const io::CheckpointFile& good() {
  static const io::CheckpointFile file = [] {
    auto run = fresh_run();
    run->fill();
    for (int k = 0; k < 12; ++k)
      run->advance_sample();
    io::CheckpointFile f;
    run->save(f, "run");
    return io::CheckpointFile::parse(f.serialize(), kSource);
  }();
  return file;
}

template <class T>
std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
std::string bytes_of_u64(std::uint64_t v) {
  return bytes_of(std::vector<std::uint64_t>{v});
}
std::string bytes_of_f64(double v) {
  return bytes_of(std::vector<double>{v});
}

// The good checkpoint with one section replaced, serialised with a valid checksum and
// parsed again, as a file on disk would be.
io::CheckpointFile with(const std::string& name, const std::string& bytes) {
  EXPECT_TRUE(good().has(name)) << name;
  io::CheckpointFile out;
  for (const auto& n : good().names())
    out.put(n, n == name ? bytes : good().get(n));
  return io::CheckpointFile::parse(out.serialize(), kSource);
}

// The message of the InputError that restoring `f` raises: through the whole run
// (MillRun::restore, as sag_dem does), or into the engine alone (Simulation::restore_state
// with the mill's bounds). Also checks that the refused restore changed nothing the next
// restore depends on: the good checkpoint still restores into the same object.
std::string refused(const io::CheckpointFile& f, bool engine_only = false) {
  auto run = fresh_run();
  Simulation& sim = run->mill().simulation();
  std::string message;
  try {
    if (engine_only) {
      sim.restore_state(f, run->mill().state_bounds());
    } else {
      run->restore(f, "run");
    }
    ADD_FAILURE() << "the crafted checkpoint was accepted";
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_FALSE(run->mill().filled());
  EXPECT_EQ(sim.particle_count(), 0u);
  EXPECT_EQ(run->series().size(), 0u);
  run->restore(good(), "run");
  EXPECT_EQ(sim.particle_count(), 120u);
  return message;
}

void expect_all(const std::string& message, const std::vector<std::string>& parts) {
  EXPECT_NE(message.find(kSource), std::string::npos) << message;
  for (const auto& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
}

// A particle that owns at least one pair of the neighbour list.
std::size_t owner_with_pairs(const std::vector<std::uint32_t>& offsets) {
  for (std::size_t i = 1; i + 1 < offsets.size(); ++i) {
    if (offsets[i + 1] > offsets[i] && offsets[i] > 0) return i;
  }
  ADD_FAILURE() << "no particle owns a pair";
  return 0;
}

TEST(CheckpointValidation, TheGoodCheckpointRestoresAndTheRunGoesOn) {
  auto run = fresh_run();
  run->restore(good(), "run");
  EXPECT_TRUE(run->mill().filled());
  EXPECT_EQ(run->series().size(), 12u);
  EXPECT_FALSE(run->advance_sample());
}

TEST(CheckpointValidation, NonMonotonicNeighbourOffsetsAreRefused) {
  auto off = good().get_array<std::uint32_t>("sim.nl.offsets");
  const std::size_t i = owner_with_pairs(off);
  off[i] = off[i + 1] + 1;  // entry i + 1 now lies below entry i
  const std::string e = refused(with("sim.nl.offsets", bytes_of(off)));
  expect_all(e, {"section 'sim.nl.offsets'",
                 "entry " + std::to_string(i + 1) + " is " + std::to_string(off[i + 1]),
                 "below entry " + std::to_string(i), "must not decrease"});
}

TEST(CheckpointValidation, AnOffsetPastTheEndOfThePairsIsRefused) {
  auto off = good().get_array<std::uint32_t>("sim.nl.offsets");
  const std::size_t slots = good().get("sim.nl.neighbors").size() / sizeof(std::uint32_t);
  // Monotonic, but the last entries reach past the pair arrays.
  for (std::size_t k = owner_with_pairs(off); k < off.size(); ++k)
    off[k] = static_cast<std::uint32_t>(slots + 1000);
  const std::string e = refused(with("sim.nl.offsets", bytes_of(off)));
  expect_all(e, {"section 'sim.nl.offsets'", "the last entry is " + std::to_string(slots + 1000),
                 "not the " + std::to_string(slots) + " slots"});
  // And one offset far beyond the end in the middle of the list.
  off = good().get_array<std::uint32_t>("sim.nl.offsets");
  off[owner_with_pairs(off)] = 0x7fffffffu;
  expect_all(refused(with("sim.nl.offsets", bytes_of(off))),
             {"section 'sim.nl.offsets'", "must not decrease"});
  // An offset array of the wrong length.
  off.pop_back();
  expect_all(refused(with("sim.nl.offsets", bytes_of(off))),
             {"section 'sim.nl.offsets'", "holds 120 elements, not 121"});
}

TEST(CheckpointValidation, APairIndexOfNoParticleIsRefused) {
  auto nbr = good().get_array<std::uint32_t>("sim.nl.neighbors");
  ASSERT_FALSE(nbr.empty());
  nbr[nbr.size() / 2] = 123;  // N = 120
  expect_all(refused(with("sim.nl.neighbors", bytes_of(nbr))),
             {"section 'sim.nl.neighbors'", "names particle 123", "there are 120"});
  // A particle paired with itself (or a pair stored twice): not above the owner's id.
  auto off = good().get_array<std::uint32_t>("sim.nl.offsets");
  nbr = good().get_array<std::uint32_t>("sim.nl.neighbors");
  const std::size_t i = owner_with_pairs(off);
  nbr[off[i]] = static_cast<std::uint32_t>(i);
  expect_all(refused(with("sim.nl.neighbors", bytes_of(nbr))),
             {"section 'sim.nl.neighbors'", "names particle " + std::to_string(i),
              "stored once, at its smaller id"});
  // The wall history naming a wall the set-up does not have goes the same way.
  auto entries = good().get("sim.wall_entries");
  ASSERT_GE(entries.size(), 4u) << "no wall contacts";
  const std::uint32_t wall = 7;
  std::memcpy(entries.data(), &wall, sizeof wall);
  expect_all(refused(with("sim.wall_entries", entries)),
             {"section 'sim.wall_entries'", "entry 0 names wall 7", "the set-up has 1"});
}

TEST(CheckpointValidation, AHugeSeriesLengthIsRefusedBeforeAnyAllocation) {
  // The zone's bin count sized the per-bin series (std::bad_alloc).
  expect_all(refused(with("run.series.bins", bytes_of_u64(std::uint64_t{1} << 60))),
             {"section 'run.series.bins'", "1152921504606846976 dropping-zone bins",
              "the configured zone has 12"});
  // A series longer than the times it belongs to.
  auto col = good().get_array<double>("run.series.col.3");
  col.resize(col.size() + 5, 0.0);
  expect_all(refused(with("run.series.col.3", bytes_of(col))),
             {"section 'run.series.col.3'", "holds 17 elements, not 12", "one per sample"});
  // Sample times far in the future (the steady-state test would close windows for ever).
  auto t = good().get_array<double>("run.series.time");
  t.back() = 1e300;
  expect_all(refused(with("run.series.time", bytes_of(t))),
             {"section 'run.series.time'", "sample 11 is at 1e+300 s", "never decrease"});
}

TEST(CheckpointValidation, AHugeParticleCountIsRefusedAgainstTheBytesItsArraysHold) {
  const auto huge = std::uint64_t{1} << 40;
  // The engine: against the bytes of the particle arrays.
  expect_all(refused(with("sim.particles", bytes_of_u64(huge)), true),
             {"section 'sim.particles'", "1099511627776 exceeds 120",
              "the particles section sim.p.x holds 120"});
  // The mill: against its configured charge.
  expect_all(refused(with("sim.particles", bytes_of_u64(huge))),
             {"section 'mill.fill.inserted'", "1099511627776 particles",
              "configured mill's 120 particles"});
  // A particle array of another length than the count.
  auto r = good().get_array<double>("sim.p.vy");
  r.resize(119);
  expect_all(refused(with("sim.p.vy", bytes_of(r)), true),
             {"section 'sim.p.vy'", "holds 119 elements, not 120"});
}

TEST(CheckpointValidation, ANegativeOrNanRadiusIsRefused) {
  for (const double bad : {-0.02, 0.0, std::numeric_limits<double>::quiet_NaN()}) {
    auto r = good().get_array<double>("sim.p.radius");
    r[17] = bad;
    expect_all(
        refused(with("sim.p.radius", bytes_of(r))),
        {"section 'sim.p.radius'", "particle 17", "radius " + num(bad) + " m", "finite, > 0"});
  }
  // A mass or an inertia no sphere of that size has.
  auto m = good().get_array<double>("sim.p.mass");
  m[4] = -m[4];
  expect_all(refused(with("sim.p.mass", bytes_of(m))),
             {"section 'sim.p.mass'", "particle 4", "its material's is 2678 kg/m3"});
  auto inertia = good().get_array<double>("sim.p.inertia");
  inertia[4] *= 10.0;  // 4 m R²
  expect_all(refused(with("sim.p.inertia", bytes_of(inertia))),
             {"section 'sim.p.inertia'", "particle 4", "at most m R2"});
}

TEST(CheckpointValidation, AParticleFarOutsideTheDrumIsRefused) {
  auto x = good().get_array<double>("sim.p.x");
  x[9] = 1e6;
  expect_all(refused(with("sim.p.x", bytes_of(x))),
             {"section 'sim.p.x/y/z'", "particle 9", "(1e+06,", "outside the drum's bounding box"});
  // Not finite, and a reference position of the neighbour list far away.
  x[9] = std::numeric_limits<double>::infinity();
  expect_all(refused(with("sim.p.x", bytes_of(x))), {"section 'sim.p.x/y/z'", "(inf,"});
  auto z0 = good().get_array<double>("sim.nl.z0");
  z0[3] = -1e6;
  expect_all(refused(with("sim.nl.z0", bytes_of(z0))),
             {"section 'sim.nl.x0'", "particle 3", "-1e+06) m", "outside the drum's"});
  // And a speed no granular flow has.
  auto vy = good().get_array<double>("sim.p.vy");
  vy[2] = 3e8;
  expect_all(refused(with("sim.p.vy", bytes_of(vy))),
             {"section 'sim.p.vx/vy/vz'", "particle 2", "moves at 3", "the limit is 10000 m/s"});
}

// fuzz_checkpoint's first finding: a finite but huge force (2.7e142 N) passed, and the first
// half kick flung the particle beyond any grid the neighbour list could index.
TEST(CheckpointValidation, AForceOrTorqueThatWouldKickBeyondTheSpeedLimitIsRefused) {
  auto fz = good().get_array<double>("sim.p.fz");
  fz[3] = 2.742447821554476e+142;
  expect_all(refused(with("sim.p.fz", bytes_of(fz))),
             {"section 'sim.p.fx/fy/fz/tx/ty/tz'", "particle 3", "2.74245e+142",
              "half a time step would change its speed by", "the limit is 10000 m/s"});
  auto tx = good().get_array<double>("sim.p.tx");
  tx[5] = 1e30;
  expect_all(refused(with("sim.p.tx", bytes_of(tx))),
             {"section 'sim.p.fx/fy/fz/tx/ty/tz'", "particle 5", "its surface speed by"});
}

TEST(CheckpointValidation, ANegativeOrNanTimeIsRefused) {
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    expect_all(refused(with("sim.time", bytes_of_f64(bad))),
               {"section 'sim.time'", "is " + num(bad) + " s", "finite and >= 0"});
    expect_all(refused(with("sim.time", bytes_of_f64(bad)), true),
               {"section 'sim.time'", "is " + num(bad) + " s"});
  }
  // The drum's clock ahead of the engine's, and a time step above the stability limit.
  expect_all(refused(with("mill.frame.time", bytes_of_f64(1e9))),
             {"section 'mill.frame.time'", "is 1e+09 s"});
  const double dt = good().get_f64("sim.dt");
  expect_all(refused(with("sim.dt", bytes_of_f64(4.0 * dt)), true),
             {"section 'sim.dt'", "stability limit"});
}

// fuzz_checkpoint's second finding: a state time of 1e300 s (the fill's end, t0, kept) passed;
// the steady-state test then closed windows for ever, since 1e300 + window_s == 1e300. The
// samples must be the protocol's, one per interval up to the state's time, and the clock one
// that a double still advances by a step.
TEST(CheckpointValidation, AStateTimeFarBeyondItsSamplesOrItsStepsIsRefused) {
  const double t0 = good().get_f64("mill.t0");
  const auto t = good().get_array<double>("run.series.time");
  expect_all(refused(with("sim.time", bytes_of_f64(t0 + t.back() + 1.0))),
             {"section 'sim.time'", "the state's time", "s after the sample before it",
              "the protocol samples every 0.01 s"});
  expect_all(refused(with("sim.time", bytes_of_f64(1e300))), {"section 'sim.time'"});
  expect_all(refused(with("sim.time", bytes_of_f64(1e300)), true),
             {"section 'sim.time'", "is 1e+300 s, beyond 2^40 time steps"});
}

TEST(CheckpointValidation, ADrumMeshCacheWithBadOffsetsOrIdsIsRefused) {
  // The mesh wall's bytes: u8 driven, 3 doubles (time, θ, ω), then its cache offsets as a
  // u64 count and that many u64 entries.
  const std::string wall = good().get("sim.wall.0");
  constexpr std::size_t kOffsets = 1 + 3 * sizeof(double);
  std::uint64_t count = 0;
  std::memcpy(&count, wall.data() + kOffsets, sizeof count);
  ASSERT_EQ(count, 121u);
  std::string bad = wall;
  const std::uint64_t past = 1ull << 50;
  std::memcpy(bad.data() + kOffsets + 8 + 8 * 60, &past, sizeof past);
  expect_all(refused(with("sim.wall.0", bad)),
             {"section 'sim.wall.0'", "the drum mesh wall", "cache offset 61", "below offset 60"});
  // A count of offsets beyond the bytes that remain.
  bad = wall;
  const std::uint64_t many = ~std::uint64_t{0} / 16;
  std::memcpy(bad.data() + kOffsets, &many, sizeof many);
  expect_all(refused(with("sim.wall.0", bad)), {"section 'sim.wall.0'", "cache offsets", "remain"});
}

}  // namespace
}  // namespace sagmill::dem
