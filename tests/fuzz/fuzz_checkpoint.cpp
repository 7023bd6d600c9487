// libFuzzer target: a checkpoint (sag_dem's checkpoint.sgck container) through
// io::CheckpointFile::parse and dem::MillRun::restore (the run's series, window and spectra,
// the mill's sections, the engine's particles, neighbour list, wall history and walls), from
// memory, into the tiny mill of checkpoint_setup.hpp; and the drum mesh wall's state (the
// seed's section kMeshWallSection) through MeshDrumWall::check_state and restore_state of a
// mesh wall built once. The input's header gets a valid payload length and checksum first
// (stamp_checksum): what is fuzzed is a crafted file that passes them, the case the
// restore's own checks are for. A custom mutator mostly mutates one section's bytes and
// writes the container again, so that most inputs get past the framing.
//
// Bad input must end as a sagmill::InputError that leaves the run as it was (not filled, no
// particles, no samples). An accepted state must be usable: the round trip of the container
// is exact; a sample interval of stepping, the results and the summary's JSON run, where
// only a SimulationError (a state that is valid but unstable: the run fails, exit 1) may stop
// them; an accepted mesh-wall state restores without an error and its cache serves contact
// queries and a rebuild. Anything else is a finding. tests/fuzz/README.md.
//
// With SAGMILL_FUZZ_WRITE_SEEDS=DIR the target writes its seed corpus (checkpoints of the
// set-up after the fill, part way, averaging and done) into DIR and exits.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "checkpoint_setup.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace {

using sagmill::fuzz::kCheckpointPrefix;
using sagmill::fuzz::kMeshWallSection;

std::unique_ptr<sagmill::dem::MillRun> g_run;  // not filled: a refused restore leaves it so
std::unique_ptr<sagmill::dem::MeshDrumWall> g_mesh_wall;
// How far the inputs got, printed at exit: a corpus whose inputs never pass the restore
// would test only the refusals.
struct Counts {
  unsigned long inputs = 0, parsed = 0, restored = 0, mesh_restored = 0;
} g_counts;

void print_counts() {
  std::fprintf(stderr,
               "fuzz_checkpoint: %lu inputs, %lu parsed, %lu restored and stepped, %lu mesh-wall "
               "states restored\n",
               g_counts.inputs, g_counts.parsed, g_counts.restored, g_counts.mesh_restored);
}

void finding(const char* what) {
  std::fprintf(stderr, "fuzz_checkpoint: %s\n", what);
  std::abort();
}

// Checkpoints of the run at four stages, each with the mesh wall's state of the same run
// with the mesh drum at that stage.
void write_seeds(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  auto run = sagmill::fuzz::checkpoint_run();
  auto mesh_run = sagmill::fuzz::checkpoint_run("mesh");
  auto save = [&](const char* name) {
    sagmill::io::CheckpointFile f;
    run->save(f, kCheckpointPrefix);
    f.put(kMeshWallSection, mesh_run->mill().simulation().wall(0).save_state());
    f.write(dir / name);
    std::printf("%s: t = %.3f s, %zu samples, %zu bytes\n", (dir / name).c_str(), run->time_s(),
                run->series().size(), f.serialize().size());
  };
  auto both = [&](auto&& step) {
    step(*run);
    step(*mesh_run);
  };
  both([](sagmill::dem::MillRun& r) { r.fill(); });
  save("state-filled.sgck");
  both([](sagmill::dem::MillRun& r) {
    for (int k = 0; k < 4; ++k)
      r.advance_sample();
  });
  save("state-turning.sgck");
  both([](sagmill::dem::MillRun& r) {
    while (!r.averaging())
      r.advance_sample();
    for (int k = 0; k < 3; ++k)
      r.advance_sample();
  });
  save("state-averaging.sgck");
  both([](sagmill::dem::MillRun& r) {
    while (!r.advance_sample()) {
    }
  });
  save("state-done.sgck");
}

// The mesh wall's state: refused, or restored and used as the engine would use it.
void fuzz_mesh_wall(const std::string& bytes) {
  sagmill::dem::MeshDrumWall& wall = *g_mesh_wall;
  try {
    wall.check_state(bytes);
  } catch (const sagmill::InputError&) {
    return;
  }
  try {
    wall.restore_state(bytes);
  } catch (const sagmill::InputError&) {
    finding("a mesh-wall state that passed check_state was refused by restore_state");
  }
  ++g_counts.mesh_restored;
  // The cache serves every sphere it holds, at a point near the shell (inside the reach of
  // a fuzzed cache, or not: the BVH then answers), and a rebuild from there keeps or
  // replaces each cache.
  constexpr std::size_t n = 16;  // the 12 spheres of the charge and 4 the cache never saw
  std::vector<double> x(n, 0.05), y(n, -0.2), z(n, 0.05), r(n, 0.02);
  std::vector<std::uint8_t> reach(n, 0);
  std::vector<sagmill::dem::WallContact> contacts;
  for (std::size_t i = 0; i < n; ++i) {
    (void)wall.cached_candidates(i);
    wall.find_contacts(i, {x[i], y[i], z[i]}, r[i], contacts);
  }
  wall.mark_reachable(n, x.data(), y.data(), z.data(), r.data(), 0.02, reach.data());
  (void)wall.needs_rebuild();
  wall.rebuild(n, x.data(), y.data(), z.data(), r.data(), 0.02);
}

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

// Mostly mutates the bytes of one section and writes the container again, so that the
// mutations reach the state's checks instead of breaking the container's framing (which
// libFuzzer's own mutations, one time in eight, still do).
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  if (rng() % 8 != 0) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    sagmill::fuzz::stamp_checksum(bytes);
    try {
      const auto file = sagmill::io::CheckpointFile::parse(bytes, "mutate");
      const auto names = file.names();
      if (!names.empty()) {
        const std::string& name = names[rng() % names.size()];
        std::string section = file.get(name);
        const std::size_t rest = size - section.size();
        const std::size_t room = std::max(section.size(), max_size > rest ? max_size - rest : 0);
        const std::size_t used = section.size();
        section.resize(std::max<std::size_t>(room, 1));
        section.resize(LLVMFuzzerMutate(reinterpret_cast<std::uint8_t*>(section.data()), used,
                                        section.size()));
        sagmill::io::CheckpointFile out;
        for (const auto& n : names)
          out.put(n, n == name ? section : file.get(n));
        const std::string again = out.serialize();
        if (again.size() <= max_size) {
          std::memcpy(data, again.data(), again.size());
          return again.size();
        }
      }
    } catch (const sagmill::InputError&) {
      // not a container: mutate it as bytes
    }
  }
  return LLVMFuzzerMutate(data, size, max_size);
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omp_set_num_threads(1);
  if (const char* dir = std::getenv("SAGMILL_FUZZ_WRITE_SEEDS")) {
    write_seeds(dir);
    std::exit(0);
  }
  std::atexit(print_counts);
  static const auto at_rest = std::make_shared<sagmill::dem::DrumMotion>();
  g_mesh_wall = sagmill::fuzz::checkpoint_mesh_wall(at_rest);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ++g_counts.inputs;
  std::string bytes(reinterpret_cast<const char*>(data), size);
  sagmill::fuzz::stamp_checksum(bytes);
  sagmill::io::CheckpointFile file;
  try {
    file = sagmill::io::CheckpointFile::parse(bytes, "fuzz.sgck");
  } catch (const sagmill::InputError&) {
    return 0;
  }
  ++g_counts.parsed;
  const std::string again = file.serialize();
  if (sagmill::io::CheckpointFile::parse(again, "again").serialize() != again) {
    finding("the container does not read back what it wrote");
  }
  if (file.has(kMeshWallSection)) fuzz_mesh_wall(file.get(kMeshWallSection));
  if (!g_run) g_run = sagmill::fuzz::checkpoint_run();
  sagmill::dem::MillRun& run = *g_run;
  try {
    run.restore(file, kCheckpointPrefix);
  } catch (const sagmill::InputError&) {
    if (run.mill().filled() || run.mill().simulation().particle_count() != 0 ||
        run.series().size() != 0) {
      finding("a refused checkpoint changed the run");
    }
    return 0;
  }
  ++g_counts.restored;
  try {
    run.advance_sample();
    (void)run.result(true);
    (void)run.probes_json(true).dump();
    (void)run.steady_state_json(true).dump();
    (void)run.timeseries_csv("# fuzz");
  } catch (const sagmill::SimulationError&) {
    // a valid but unstable state: the run fails (exit 1), as a run of its own would
  }
  g_run.reset();  // filled now: the next input needs a fresh run
  return 0;
}
