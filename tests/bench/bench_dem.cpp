// Throughput of the DEM engine on a dense, settled bed of 75 mm Table 1 ore spheres
// (e = 0.5, μ = 0.5, constant-torque rolling resistance μ_r = 0.05) in a box.
//
// The 10k bed is poured from a loose lattice and settled once; larger beds tile it side
// by side and settle the seams briefly, so every size has the same depth and packing and
// the cost per particle-step can be compared across sizes.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"

namespace {

using namespace sagmill::dem;

constexpr double kRadius = 0.0375;
constexpr int kSide = 25;    // lattice columns per side of the 10k tile
constexpr int kLayers = 16;  // 25 x 25 x 16 = 10,000
constexpr double kSpacing = 1.1 * 2.0 * kRadius;
constexpr double kTile = kSide * kSpacing;  // footprint edge of one tile (m)

MaterialTable ore_table() {
  MaterialTable t;
  const int ore = t.add({"ore", 2678.0, 2.3e7, 0.3});
  const int liner = t.add({"liner", 7850.0, 1.0e10, 0.3});
  Interaction i;
  i.restitution = 0.5;
  i.sliding_friction = 0.5;
  i.rolling_friction = 0.05;
  t.set_interaction(ore, ore, i);
  t.set_interaction(ore, liner, i);
  t.set_interaction(liner, liner, i);
  return t;
}

struct Bed {
  std::vector<Vec3> positions;
  int tiles_x = 1, tiles_z = 1;
};

std::unique_ptr<Simulation> make_sim(const Bed& bed, const std::string& rolling = "cdt") {
  SimulationSettings s;
  s.model.rolling = rolling;
  auto sim = std::make_unique<Simulation>(s, ore_table());
  for (const Vec3& p : bed.positions)
    sim->add_particle({p, {}, {}, kRadius, 0});
  const double height = (kLayers + 2) * kSpacing;
  sim->add_wall(std::make_unique<BoxWall>(
      Vec3{0, 0, 0}, Vec3{bed.tiles_x * kTile, height, bed.tiles_z * kTile}, 1));
  return sim;
}

std::vector<Vec3> positions_of(const Simulation& sim) {
  const auto& p = sim.particles();
  std::vector<Vec3> out(p.size());
  // In stable-id order, so that tiles are copies of the same arrangement.
  for (std::size_t k = 0; k < p.size(); ++k)
    out[p.id[k]] = p.position(k);
  return out;
}

// Settled beds are cached as raw doubles in the build folder (delete to rebuild): never in
// the working folder, where they ended up committed once.
std::string cache_file(int tiles_x, int tiles_z) {
  return std::string(SAGMILL_BENCH_CACHE_DIR) + "/bench_dem_bed_" + std::to_string(tiles_x) + "x" +
         std::to_string(tiles_z) + ".bin";
}

bool load_cached(Bed& bed) {
  std::FILE* f = std::fopen(cache_file(bed.tiles_x, bed.tiles_z).c_str(), "rb");
  if (!f) return false;
  const std::size_t n =
      static_cast<std::size_t>(bed.tiles_x * bed.tiles_z) * kSide * kSide * kLayers;
  bed.positions.resize(n);
  const bool ok = std::fread(bed.positions.data(), sizeof(Vec3), n, f) == n;
  std::fclose(f);
  return ok;
}

void save_cached(const Bed& bed) {
  const std::string name = cache_file(bed.tiles_x, bed.tiles_z);
  const std::string tmp = name + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return;
  const bool ok = std::fwrite(bed.positions.data(), sizeof(Vec3), bed.positions.size(), f) ==
                  bed.positions.size();
  if (std::fclose(f) == 0 && ok) std::rename(tmp.c_str(), name.c_str());
}

const Bed& settled_bed(int tiles_x, int tiles_z) {
  static std::map<std::pair<int, int>, Bed> cache;
  auto it = cache.find({tiles_x, tiles_z});
  if (it != cache.end()) return it->second;
  Bed bed;
  bed.tiles_x = tiles_x;
  bed.tiles_z = tiles_z;
  if (load_cached(bed)) {
    return cache.emplace(std::make_pair(tiles_x, tiles_z), std::move(bed)).first->second;
  }
  if (tiles_x == 1 && tiles_z == 1) {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> jitter(-0.04 * kRadius, 0.04 * kRadius);
    for (int j = 0; j < kLayers; ++j) {
      for (int i = 0; i < kSide; ++i) {
        for (int k = 0; k < kSide; ++k) {
          bed.positions.push_back({(i + 0.5) * kSpacing + jitter(rng),
                                   (j + 0.5) * kSpacing + jitter(rng),
                                   (k + 0.5) * kSpacing + jitter(rng)});
        }
      }
    }
    auto sim = make_sim(bed);
    sim->step(4000);  // ~1.1 s: poured, collapsed and at rest
    bed.positions = positions_of(*sim);
  } else {
    const Bed& one = settled_bed(1, 1);
    for (int a = 0; a < tiles_x; ++a) {
      for (int b = 0; b < tiles_z; ++b) {
        for (const Vec3& p : one.positions)
          bed.positions.push_back({p.x + a * kTile, p.y, p.z + b * kTile});
      }
    }
    auto sim = make_sim(bed);
    sim->step(3000);  // let the seams, where the tile walls were, close up and come to rest
    bed.positions = positions_of(*sim);
  }
  save_cached(bed);
  return cache.emplace(std::make_pair(tiles_x, tiles_z), std::move(bed)).first->second;
}

void BM_SettledBed(benchmark::State& state) {
  const int tiles_x = static_cast<int>(state.range(0));
  const int tiles_z = static_cast<int>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  const Bed& bed = settled_bed(tiles_x, tiles_z);
  omp_set_num_threads(threads);
  auto sim = make_sim(bed);
  sim->initialize();
  sim->step(50);  // warm caches, first rebuilds
  const std::size_t rebuilds0 = sim->neighbor_rebuilds();
  const std::uint64_t steps0 = sim->step_count();
  constexpr int kSteps = 20;
  for (auto _ : state)
    sim->step(kSteps);
  const double n = static_cast<double>(sim->particles().size());
  const double particle_steps = n * kSteps * static_cast<double>(state.iterations());
  state.counters["particles"] = n;
  state.counters["threads"] = threads;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
  state.counters["s_per_particle_step"] =
      benchmark::Counter(particle_steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["bytes_per_particle"] = static_cast<double>(sim->memory_bytes()) / n;
  state.counters["contacts_per_particle"] = static_cast<double>(sim->contact_count()) / n;
  state.counters["neighbours_per_particle"] =
      static_cast<double>(sim->neighbor_list().pair_count()) / n;
  state.counters["steps_per_rebuild"] =
      static_cast<double>(sim->step_count() - steps0) /
      std::max<double>(1.0, static_cast<double>(sim->neighbor_rebuilds() - rebuilds0));
  state.counters["ke_per_particle_J"] = sim->kinetic_energy() / n;
}

// {tiles in x, tiles in z, threads}: 1x1 = 10k, 5x2 = 100k, 6x5 = 300k particles.
BENCHMARK(BM_SettledBed)
    ->Args({1, 1, 1})
    ->Args({1, 1, 2})
    ->Args({5, 2, 1})
    ->Args({5, 2, 2})
    ->Args({6, 5, 1})
    ->Args({6, 5, 2})
    ->ArgNames({"tiles_x", "tiles_z", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(5.0);

// --state_hash=cdt|epsd [--steps=N]: pours the 10k lattice (as the first settled bed) with
// that rolling model, runs N steps (default 4000: poured, collapsed and at rest) on
// OMP_NUM_THREADS threads and prints a hash of the final positions and velocities. The same
// hash from two builds, or two thread counts, means the same trajectory bit for bit.
int state_hash(const std::string& rolling, std::uint64_t steps) {
  Bed bed;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> jitter(-0.04 * kRadius, 0.04 * kRadius);
  for (int j = 0; j < kLayers; ++j) {
    for (int i = 0; i < kSide; ++i) {
      for (int k = 0; k < kSide; ++k) {
        bed.positions.push_back({(i + 0.5) * kSpacing + jitter(rng),
                                 (j + 0.5) * kSpacing + jitter(rng),
                                 (k + 0.5) * kSpacing + jitter(rng)});
      }
    }
  }
  auto sim = make_sim(bed, rolling);
  sim->step(steps);
  const auto& p = sim->particles();
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the bits, in stable-id order
  std::vector<std::size_t> slot(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    slot[p.id[k]] = k;
  for (std::size_t s : slot) {
    for (double v : {p.x[s], p.y[s], p.z[s], p.vx[s], p.vy[s], p.vz[s]}) {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      h = (h ^ b) * 1099511628211ull;
    }
  }
  std::printf("10k bed, rolling %s, %llu steps on %d threads: state hash %016llx\n",
              rolling.c_str(), static_cast<unsigned long long>(steps), omp_get_max_threads(),
              static_cast<unsigned long long>(h));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string rolling;
  std::uint64_t steps = 4000;
  for (int k = 1; k < argc; ++k) {
    if (std::strncmp(argv[k], "--state_hash=", 13) == 0) rolling = argv[k] + 13;
    if (std::strncmp(argv[k], "--steps=", 8) == 0) {
      steps = static_cast<std::uint64_t>(std::strtoull(argv[k] + 8, nullptr, 10));
    }
  }
  if (!rolling.empty()) return state_hash(rolling, steps);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
