// The live DEM charge through the co-simulation (dem_charge.hpp, cosimulation.hpp), on a
// small drum: the same bits on one and two threads, and resumed from a checkpoint.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "sagmill/control/cosimulation.hpp"
#include "sagmill/control/dem_charge.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/engine/parallel_threshold.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/data_path.hpp"

namespace {

using namespace sagmill::control;
namespace dem = sagmill::dem;

// A Φ1 × 0.3 m drum with 12 lifters (data/sag_dem/small-drum.toml's), `ore` spheres of
// `size_mm`, settled for at most 0.3 s.
dem::MillSpec small_drum(std::size_t ore, double size_mm) {
  const std::string text =
      "materials_file = \"" +
      sagmill::io::find_data_file("materials/paper-table1.toml").generic_string() +
      "\"\n"
      "[drum]\ndiameter_m = 1.0\nlength_m = 0.3\nshell_segments = 96\naxial_segments = 3\n"
      "[drum.lifters]\ncount = 12\nheight_m = 0.05\ntop_width_m = 0.04\nface_angle_deg = 20.0\n"
      "[charge]\nore_count = " +
      std::to_string(ore) + "\nore_size_mm = " + std::to_string(size_mm) +
      "\nfill = \"packing\"\nseed = 3\nsettle_max_s = 0.3\n";
  const auto cfg = sagmill::io::Config::parse(text, "small-drum.toml");
  auto spec = dem::read_mill_spec(cfg.root(), ".");
  cfg.reject_unknown_keys();
  return spec;
}

// The paper's motor on the small drum through a 10:1 gear, from rest to 30 rad/s (the
// drum at 3 rad/s, 68 % of its critical speed).
CoSimulationSetup small_drive(double duration_s) {
  CoSimulationSetup cs;
  auto& d = cs.drive;
  d.motor.frame = SpeedFrame::kMechanical;
  d.motor.inertia_kg_m2 = 0.3;
  d.controller.kind = ControllerKind::kImproved;
  d.controller.sample_period_s = 1e-3;
  d.target_speed = 30.0;
  d.initial_speed = 0.0;
  d.duration_s = duration_s;
  cs.gear.ratio = 10.0;
  return cs;
}

struct Trace {
  std::vector<double> bits;  // every sample's speed, current and held torque, the charge's
  CoSimulationResult result;
};

Trace collect(CoSimulationResult r) {
  Trace out;
  const auto& s = r.drive.series;
  for (std::size_t i = 0; i < s.size(); ++i)
    out.bits.insert(out.bits.end(),
                    {s.omega_m[i], s.iq[i], s.torque_load[i], r.charge_torque_mill_n_m[i]});
  out.bits.insert(out.bits.end(), {r.drive.motor_energy_j, r.charge_energy_j});
  out.result = std::move(r);
  return out;
}

void expect_same_bits(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.bits.size(), b.bits.size());
  for (std::size_t i = 0; i < a.bits.size(); ++i)
    ASSERT_EQ(a.bits[i], b.bits[i]) << "value " << i;
}

// 2200 spheres of 25 mm: above kSerialBelow, so the engine's loops really split between the
// two threads. A short settle and 20 coupling intervals (220 engine steps) from rest.
TEST(DemCoSimulation, TheSameBitsOnOneAndTwoThreads) {
  auto spec = small_drum(2200, 25.0);
  spec.charge.settle_min_time_s = 0.02;
  spec.charge.settle_max_time_s = 0.05;
  const int saved = omp_get_max_threads();
  std::vector<Trace> runs;
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    DemCharge charge(spec, 0.0, {});
    ASSERT_GT(charge.mill().simulation().particle_count(), dem::kSerialBelow);
    runs.push_back(collect(cosimulate(small_drive(0.02), charge)));
  }
  omp_set_num_threads(saved);
  expect_same_bits(runs[0], runs[1]);
  // It did run: the drum turned and the charge pushed back.
  const auto& r = runs[0].result;
  EXPECT_GT(r.drive.series.omega_m.back(), 0.1);
  EXPECT_GT(r.charge_steps, 200u);
  EXPECT_NE(r.charge_torque_mill_n_m.back(), 0.0);
}

// The tests' small drum (300 × 40 mm): spun up for 0.1 s, stopped at 0.05 s with a
// checkpoint of the loop and the engine, resumed into a mill built from the spec alone.
TEST(DemCoSimulation, ResumedFromACheckpointTheRunIsTheSameBitForBit) {
  auto spec = small_drum(300, 40.0);
  spec.charge.settle_max_time_s = 0.2;
  DemChargeOptions o;
  o.warmup_s = 0.02;
  o.warmup_average_s = 0.01;
  const auto drive = small_drive(0.1);
  DemCharge whole_charge(spec, 0.0, o);
  const Trace whole = collect(cosimulate(drive, whole_charge));

  std::string written;
  CoSimulationOptions stop;
  int asked = 0;
  stop.stop = [&] { return ++asked == 50; };
  stop.write_checkpoint = [&](sagmill::io::CheckpointFile& f) { written = f.serialize(); };
  DemCharge first_charge(spec, 0.0, o);
  const auto first = cosimulate(drive, first_charge, stop);
  ASSERT_TRUE(first.stopped);
  ASSERT_FALSE(written.empty());
  const auto ckpt = sagmill::io::CheckpointFile::parse(written, "test");
  auto resumed_charge = DemCharge::for_restore(spec);
  resumed_charge->restore_state(ckpt);
  const Trace resumed = collect(cosimulate(drive, *resumed_charge, {}, &ckpt));
  expect_same_bits(whole, resumed);
  EXPECT_EQ(whole.result.charge_steps, resumed.result.charge_steps);
  EXPECT_EQ(whole_charge.mill().simulation().step_count(),
            resumed_charge->mill().simulation().step_count());
  EXPECT_NE(whole.result.charge_torque_mill_n_m.back(), 0.0);
}

}  // namespace
