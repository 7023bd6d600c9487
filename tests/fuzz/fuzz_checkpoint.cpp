// libFuzzer target: a checkpoint (sag_dem's checkpoint.sgck container) through
// io::CheckpointFile::parse and dem::MillRun::restore (the run's series, window and spectra,
// the mill's sections, the engine's particles, neighbour list, wall history and the mesh
// wall's cache), from memory, into the tiny mill of checkpoint_setup.hpp. The input's header
// gets a valid payload length and checksum first (stamp_checksum): what is fuzzed is a
// crafted file that passes them, the case the restore's own checks are for.
//
// Bad input must end as a sagmill::InputError that leaves the run as it was (not filled, no
// particles, no samples). An accepted state must be usable: the round trip of the container
// is exact, and a sample interval of stepping, the results and the summary's JSON run, where
// only a SimulationError (a state that is valid but unstable: the run fails, exit 1) may
// stop them. Anything else is a finding. tests/fuzz/README.md.
//
// With SAGMILL_FUZZ_WRITE_SEEDS=DIR the target writes its seed corpus (checkpoints of the
// set-up after the fill, part way, averaging and done) into DIR and exits.
#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "checkpoint_setup.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace {

using sagmill::fuzz::kCheckpointPrefix;

std::unique_ptr<sagmill::dem::MillRun> g_run;  // not filled: a refused restore leaves it so

void finding(const char* what) {
  std::fprintf(stderr, "fuzz_checkpoint: %s\n", what);
  std::abort();
}

void write_seeds(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  auto run = sagmill::fuzz::checkpoint_run();
  auto save = [&](const char* name) {
    sagmill::io::CheckpointFile f;
    run->save(f, kCheckpointPrefix);
    f.write(dir / name);
    std::printf("%s: t = %.3f s, %zu samples, %zu bytes\n", (dir / name).c_str(), run->time_s(),
                run->series().size(), f.serialize().size());
  };
  run->fill();
  save("state-filled.sgck");
  for (int k = 0; k < 8; ++k)
    run->advance_sample();
  save("state-turning.sgck");
  while (!run->averaging())
    run->advance_sample();
  for (int k = 0; k < 5; ++k)
    run->advance_sample();
  save("state-averaging.sgck");
  while (!run->advance_sample()) {
  }
  save("state-done.sgck");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  omp_set_num_threads(1);
  if (const char* dir = std::getenv("SAGMILL_FUZZ_WRITE_SEEDS")) {
    write_seeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  sagmill::fuzz::stamp_checksum(bytes);
  sagmill::io::CheckpointFile file;
  try {
    file = sagmill::io::CheckpointFile::parse(bytes, "fuzz.sgck");
  } catch (const sagmill::InputError&) {
    return 0;
  }
  const std::string again = file.serialize();
  if (sagmill::io::CheckpointFile::parse(again, "again").serialize() != again) {
    finding("the container does not read back what it wrote");
  }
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
