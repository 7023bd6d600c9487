// The seed corpus of the checkpoint fuzz target (tests/fuzz/checkpoint/): every state-*.sgck
// is a checkpoint of the target's set-up (tests/fuzz/checkpoint_setup.hpp) that restores and
// runs on, so that the fuzzer starts from states that pass every check; every regress-*.sgck
// is a finding of the fuzzer (tests/fuzz/README.md) and must be refused with an InputError
// that leaves the run as it was, its header stamped with a valid checksum as the fuzzer
// does.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "../fuzz/checkpoint_setup.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> seeds(const std::string& prefix) {
  std::vector<fs::path> out;
  for (const auto& e :
       fs::directory_iterator(sagmill::test::data_path("../tests/fuzz/checkpoint"))) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(CheckpointSeeds, EveryStateSeedRestoresIntoTheFuzzSetupAndRunsOn) {
  const auto states = seeds("state-");
  ASSERT_GE(states.size(), 4u);
  const auto wall =
      sagmill::fuzz::checkpoint_mesh_wall(std::make_shared<sagmill::dem::DrumMotion>());
  for (const auto& p : states) {
    SCOPED_TRACE(p.string());
    const auto file = sagmill::io::CheckpointFile::read(p);
    wall->restore_state(file.get(sagmill::fuzz::kMeshWallSection));
    EXPECT_FALSE(wall->cached_candidates(0).empty() && wall->cached_candidates(5).empty() &&
                 wall->cached_candidates(11).empty());
    auto run = sagmill::fuzz::checkpoint_run();
    run->restore(file, sagmill::fuzz::kCheckpointPrefix);
    EXPECT_TRUE(run->mill().filled());
    EXPECT_EQ(run->mill().simulation().particle_count(), 12u);
    EXPECT_EQ(run->done(), p.filename() == "state-done.sgck");
    run->advance_sample();
    EXPECT_GT(run->time_s(), 0.0);
  }
}

TEST(CheckpointSeeds, EveryFindingOfTheFuzzerIsRefusedWithAnInputError) {
  for (const auto& p : seeds("regress-")) {
    SCOPED_TRACE(p.string());
    std::string bytes = read(p);
    sagmill::fuzz::stamp_checksum(bytes);
    auto run = sagmill::fuzz::checkpoint_run();
    try {
      run->restore(sagmill::io::CheckpointFile::parse(bytes, p.filename().string()),
                   sagmill::fuzz::kCheckpointPrefix);
      ADD_FAILURE() << "accepted";
    } catch (const sagmill::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(run->mill().filled());
    EXPECT_EQ(run->mill().simulation().particle_count(), 0u);
  }
}

}  // namespace
