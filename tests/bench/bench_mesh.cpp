// Drum-mesh wall micro-benchmarks for the default drum (data/drum/paper-drum.toml values:
// Φ6 × 4 m, 24 lifters 150 × 150 mm, 20°; 8160 triangles) and a 10,000 × 75 mm charge lying
// in the lower part of the drum, half of it against the shell and lifters.
//   BM_BvhCandidates     Bullet-BVH query + exact distance filter per sphere (rebuild cost)
//   BM_ExactContact      exact contact + dedup on the cached candidates per sphere
//   BM_FindContacts      MeshDrumWall::find_contacts per sphere (frame transform, cache
//                        check, exact contact, wall velocity), 1 or 2 OpenMP threads
//   BM_Rebuild           MeshDrumWall::rebuild for all spheres, 1 or 2 threads
// Items/s are spheres per second.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_bvh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"

namespace {

using namespace sagmill::dem;

struct Setup {
  TriangleMesh mesh = generate_drum_mesh(DrumParameters{});
  std::vector<double> x, y, z, r;
  Setup() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < 10000; ++i) {
      // Bottom of the drum, between −140° and −40°, from the lifter tops to 0.5 m inside.
      const double a = (-140.0 + 100.0 * u(rng)) * pi / 180.0;
      const double rho = 2.96 - 0.5 * u(rng) * u(rng);
      x.push_back(rho * std::cos(a));
      y.push_back(rho * std::sin(a));
      z.push_back(0.03 + 3.94 * u(rng));
      r.push_back(0.0375);
    }
  }
  static const Setup& get() {
    static const Setup s;
    return s;
  }
};

constexpr double kSkin = 0.0075;  // 0.1 d

void BM_BvhCandidates(benchmark::State& state) {
  const Setup& s = Setup::get();
  const MeshBvh bvh(s.mesh);
  std::vector<std::uint32_t> out;
  std::size_t i = 0, total = 0;
  for (auto _ : state) {
    bvh.candidates({s.x[i], s.y[i], s.z[i]}, s.r[i], 2 * kSkin, out);
    total += out.size();
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % s.x.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["candidates_per_sphere"] =
      static_cast<double>(total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BvhCandidates);

void BM_ExactContact(benchmark::State& state) {
  const Setup& s = Setup::get();
  const MeshBvh bvh(s.mesh);
  const MeshFeatures features(s.mesh);
  std::vector<std::vector<std::uint32_t>> cache(s.x.size());
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    bvh.candidates({s.x[i], s.y[i], s.z[i]}, s.r[i], 2 * kSkin, cache[i]);
  }
  std::vector<WallContact> out;
  std::size_t i = 0, contacts = 0;
  for (auto _ : state) {
    out.clear();
    sphere_mesh_contacts(features, cache[i].data(), cache[i].size(), {s.x[i], s.y[i], s.z[i]},
                         s.r[i], out);
    contacts += out.size();
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % s.x.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts_per_sphere"] =
      static_cast<double>(contacts) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ExactContact);

void BM_FindContacts(benchmark::State& state) {
  const Setup& s = Setup::get();
  const int threads = static_cast<int>(state.range(0));
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(1.5));
  MeshDrumWall wall(s.mesh, motion, 0);
  motion->advance_to(0.0);
  const std::size_t n = s.x.size();
  wall.rebuild(n, s.x.data(), s.y.data(), s.z.data(), s.r.data(), kSkin);
  motion->advance_to(1e-3);  // turned by 4.5 mm at the shell: the cache still serves
  std::vector<std::vector<WallContact>> out(n);
  const auto count = static_cast<std::ptrdiff_t>(n);
  for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const auto i = static_cast<std::size_t>(k);
      out[i].clear();
      wall.find_contacts(i, {s.x[i], s.y[i], s.z[i]}, s.r[i], out[i]);
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * count);
  state.counters["stale"] = static_cast<double>(wall.stale_queries());
}
BENCHMARK(BM_FindContacts)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_Rebuild(benchmark::State& state) {
  const Setup& s = Setup::get();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(1.5));
  MeshDrumWall wall(s.mesh, motion, 0);
  const std::size_t n = s.x.size();
  for (auto _ : state) {
    wall.rebuild(n, s.x.data(), s.y.data(), s.z.data(), s.r.data(), kSkin);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Rebuild)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
