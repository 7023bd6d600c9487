// Throughput of the whole engine step in the full default drum: the paper's Φ6 × 4 m drum
// with 24 lifters (data/drum/paper-drum.toml defaults, MeshDrumWall), 10,000 × 75 mm Table 1
// ore (e = 0.5, μ = 0.5, CDT rolling μ_r = 0.05, the wall with the same properties as in
// scripts/liggghts/drum.in), dt = 2.7e-4 s, turning at 1.5 rad/s in steady state.
//
// The charge is filled (packing), settled and turned for `SAGMILL_BENCH_SPINUP_S` (default
// 4 s) once, then copied for each run. BM_SliceStep: the same drum as an axially periodic
// slice of `SAGMILL_BENCH_SLICE_M` (default 0.5 m) at the same fill (10,000 × ℓ/4 spheres,
// no end walls, periodic z). Options before the benchmark flags:
//   --export_stl=FILE   write the default drum mesh as ASCII STL (for LIGGGHTS) and exit
//   --save_state=FILE   fill and spin up as above, write a checkpoint and exit
//   --run_state=FILE [--steps=N]  restore that checkpoint, run N steps (default 300) on
//                       OMP_NUM_THREADS threads, print the rate and a hash of the final
//                       positions and velocities, and exit: a fixed, repeatable piece of
//                       steady rotation for `valgrind --tool=callgrind` (instruction counts
//                       are steady on a loaded machine) and for comparing two builds (the
//                       same hash means the same trajectory, bit for bit)
//   build/tests/bench/bench_drum --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/dem/drum/mesh_io.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/io/checkpoint_file.hpp"

namespace {

using namespace sagmill::dem;

MillSpec drum_spec() {
  MillSpec s;  // DrumParameters defaults = data/drum/paper-drum.toml
  MaterialTable t;
  t.add({"ore", 2678.0, 2.3e7, 0.3});
  t.add({"steel", 7850.0, 1.0e10, 0.3});
  Interaction i;
  i.restitution = 0.5;
  i.sliding_friction = 0.5;
  i.rolling_friction = 0.05;
  t.set_interaction(0, 0, i);
  t.set_interaction(0, 1, i);
  t.set_interaction(1, 1, i);
  s.materials = t;
  s.liner_material = "ore";  // LIGGGHTS' drum.in gives the mesh the ore's properties
  s.charge.ore_count = 10000;
  s.charge.ore_diameter_m = 0.075;
  s.charge.settle_max_time_s = 3.0;
  s.simulation.time_step = 2.7e-4;
  s.simulation.skin_fraction = 0.5;  // 37.5 mm, as drum.in's "neighbor ${radius} bin"
  if (const char* e = std::getenv("SAGMILL_BENCH_SKIN_FRACTION")) {
    s.simulation.skin_fraction = std::atof(e);
  }
  s.simulation.model.rolling = "cdt";
  s.speed = OmegaSchedule::ramp(0.0, 1.5, 0.0, 0.5);
  return s;
}

MillSpec slice_spec() {
  MillSpec s = drum_spec();
  s.slice = true;
  s.periodic = true;
  const char* e = std::getenv("SAGMILL_BENCH_SLICE_M");
  s.slice_length_m = e != nullptr ? std::atof(e) : 0.5;
  return s;
}

std::unique_ptr<Mill> spun_up(const MillSpec& spec) {
  auto m = std::make_unique<Mill>(spec);
  m->fill();
  const char* e = std::getenv("SAGMILL_BENCH_SPINUP_S");
  m->rotate(e != nullptr ? std::atof(e) : 4.0, 0.5);
  const ChargeState c = m->charge_state();
  std::fprintf(stderr,
               "drum: %zu particles over %.3g m%s, fill %.2f %% solid / %.2f %% bulk, power "
               "%.1f kW (full-drum equivalent %.1f kW), %.0f %% riding over the top\n",
               m->simulation().particles().size(), m->length_m(),
               m->periodic() ? " (periodic slice)" : "", 100.0 * m->fill_report().solid_fraction,
               100.0 * m->fill_report().bulk_fraction, 1e-3 * m->drum_power_w(),
               1e-3 * m->drum_power_w() * m->full_drum_factor(),
               100.0 * c.fraction_riding_over_top);
  return m;
}

Mill& steady_mill() {
  static std::unique_ptr<Mill> mill = spun_up(drum_spec());
  return *mill;
}

Mill& steady_slice() {
  static std::unique_ptr<Mill> mill = spun_up(slice_spec());
  return *mill;
}

void time_steps(benchmark::State& state, Mill& m) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  const std::size_t n = m.simulation().particles().size();
  const std::size_t rebuilds0 = m.simulation().neighbor_rebuilds();
  const std::size_t stale0 = m.stale_queries(), queries0 = m.wall_queries();
  std::uint64_t steps = 0;
  for (auto _ : state) {
    m.advance(100);
    steps += 100;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps * n));
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps * n), benchmark::Counter::kIsRate);
  state.counters["rebuild_every"] =
      static_cast<double>(steps) /
      static_cast<double>(m.simulation().neighbor_rebuilds() - rebuilds0 + 1);
  state.counters["stale_fraction"] =
      static_cast<double>(m.stale_queries() - stale0) /
      static_cast<double>(std::max<std::size_t>(1, m.wall_queries() - queries0));
  state.counters["power_kW"] = 1e-3 * m.drum_power_w();
  // Wall time per simulated second (s/s) and the drum-length-normalised power.
  state.counters["s_per_sim_s"] =
      benchmark::Counter(static_cast<double>(steps) * m.simulation().time_step(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["full_drum_kW"] = 1e-3 * m.drum_power_w() * m.full_drum_factor();
  omp_set_num_threads(omp_get_num_procs());
}

void BM_DrumStep(benchmark::State& state) {
  time_steps(state, steady_mill());
}
void BM_SliceStep(benchmark::State& state) {
  time_steps(state, steady_slice());
}
BENCHMARK(BM_DrumStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);
BENCHMARK(BM_SliceStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

int run_state(const std::string& path, std::uint64_t steps) {
  Mill m(drum_spec());
  m.restore_state(sagmill::io::CheckpointFile::read(path));
  const sagmill::dem::PhaseTimes pt0 = m.simulation().phase_times();
  const auto bt0 = m.simulation().neighbor_list().build_times();
  const std::size_t rebuilds0 = m.simulation().neighbor_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  m.advance(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sagmill::dem::PhaseTimes& pt = m.simulation().phase_times();
  const auto& bt = m.simulation().neighbor_list().build_times();
  std::printf(
      "passes (s): pair %.3f, gather %.3f, rebuild %.3f (list %.3f: grid %.3f, search %.3f, "
      "group %.3f, merge %.3f, reaction index %.3f; walls %.3f), other %.3f; %zu rebuilds\n",
      pt.pair_s - pt0.pair_s, pt.wall_s - pt0.wall_s, pt.rebuild_s - pt0.rebuild_s,
      pt.rebuild_list_s - pt0.rebuild_list_s, bt.grid_s - bt0.grid_s, bt.search_s - bt0.search_s,
      bt.group_s - bt0.group_s, bt.merge_s - bt0.merge_s, bt.reaction_s - bt0.reaction_s,
      pt.rebuild_walls_s - pt0.rebuild_walls_s,
      (pt.kick_drift_s + pt.bookkeeping_s + pt.hook_s) -
          (pt0.kick_drift_s + pt0.bookkeeping_s + pt0.hook_s),
      m.simulation().neighbor_rebuilds() - rebuilds0);
  const ParticleData& p = m.simulation().particles();
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the bits of x, y, z, vx, vy, vz
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (double v : {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i]}) {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
  }
  std::printf(
      "%llu steps of %zu particles in %.3f s on %d threads: %.3g particle-steps/s; power %.6f "
      "kW; stale %zu; state hash %016llx\n",
      static_cast<unsigned long long>(steps), p.size(), s, omp_get_max_threads(),
      static_cast<double>(steps * p.size()) / s, 1e-3 * m.drum_power_w(), m.stale_queries(),
      static_cast<unsigned long long>(h));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string run_path;
  std::uint64_t steps = 300;
  for (int k = 1; k < argc; ++k) {
    if (std::strncmp(argv[k], "--save_state=", 13) == 0) {
      sagmill::io::CheckpointFile f;
      steady_mill().save_state(f);
      f.write(argv[k] + 13);
      std::printf("wrote %s\n", argv[k] + 13);
      return 0;
    }
    if (std::strncmp(argv[k], "--run_state=", 12) == 0) run_path = argv[k] + 12;
    if (std::strncmp(argv[k], "--steps=", 8) == 0) {
      steps = static_cast<std::uint64_t>(std::strtoull(argv[k] + 8, nullptr, 10));
    }
  }
  if (!run_path.empty()) return run_state(run_path, steps);
  for (int k = 1; k < argc; ++k) {
    if (std::strncmp(argv[k], "--export_stl=", 13) == 0) {
      const std::string path = argv[k] + 13;
      write_mesh(path, generate_drum_mesh(DrumParameters{}), MeshFileFormat::stl_ascii,
                 "sagmill default drum (data/drum/paper-drum.toml)");
      std::printf("wrote %s\n", path.c_str());
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
