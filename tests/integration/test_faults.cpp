// Fault injection (issue 18): a disk that fills up during the work, as a small tmpfs mounted in
// a private mount namespace (unshare -m; skipped where that is not allowed). Whatever fails,
// the message says which file and why, the exit code is 1 (the run failed), no temporary file
// is left and no file is half-written. Read-only and unwritable folders are in the app tests
// (exit code 2 before any work).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sagmill/io/atomic_file.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using sagmill::test::app_path;
using sagmill::test::data_path;
using sagmill::test::run_command;
using sagmill::test::TempDir;

bool can_mount_tmpfs() {
  static const bool ok =
      run_command("unshare -m sh -c 'd=$(mktemp -d) && mount -t tmpfs -o size=16k tmpfs $d'")
          .exit_code == 0;
  return ok;
}

// Runs `body` (sh) with $FULL a fresh tmpfs of `size` mounted at `mount`; afterwards lists the
// folder's files (names, hidden ones too) on stdout after a "--files--" line.
sagmill::test::CommandResult on_small_disk(const fs::path& mount, const std::string& size,
                                           const std::string& body) {
  fs::create_directories(mount);
  const std::string script = "mount -t tmpfs -o size=" + size + " tmpfs " + mount.string() +
                             " && FULL=" + mount.string() + " && export FULL && (" + body +
                             "); rc=$?; echo --files--; find " + mount.string() +
                             " -type f | sort; exit $rc";
  return run_command("unshare -m sh -c '" + script + "'");
}

TEST(Faults, ADiskFullDuringADemRunStopsItWithExitCode1AndNoTemporaryFile) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "cannot mount a tmpfs here (unshare -m)";
  TempDir dir;
  const fs::path cfg = dir / "c.toml";
  sagmill::io::write_file_atomically(
      cfg, "materials_file = \"" + data_path("materials/paper-table1.toml") +
               "\"\n[drum]\ndiameter_m = 1.0\nlength_m = 0.2\nshell_segments = 96\n"
               "axial_segments = 2\n[drum.lifters]\ncount = 12\nheight_m = 0.03\n"
               "top_width_m = 0.03\n[charge]\nore_count = 200\nore_size_mm = 40.0\nseed = 3\n"
               "[speed]\nomega_rad_s = 3.0\n[run]\nmax_time_s = 0.6\naverage_s = 0.3\n"
               "[output]\nvtk_interval_s = 0.05\npng = false\n");
  // The first frames fit, a later one does not.
  const auto r =
      on_small_disk(dir / "disk", "160k",
                    app_path("sag_dem") + " run " + cfg.string() + " --out $FULL/run --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot write " + (dir / "disk").string()), std::string::npos) << r.err;
  const std::string files = r.out.substr(r.out.find("--files--"));
  EXPECT_EQ(files.find(".tmp."), std::string::npos) << files;
  EXPECT_NE(files.find("particles_000000.vtk"), std::string::npos) << files;
}

TEST(Faults, ADiskFullWhenSagFitWritesLeavesNoModelAndNoTemporaryFile) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "cannot mount a tmpfs here (unshare -m)";
  TempDir dir;
  const std::string csv = fs::path(data_path("")).parent_path().parent_path().string() +
                          "/tests/rsm/data/eq13-synthetic.csv";
  // 4 KiB: the folder's probe fits, the model file (tens of kB) does not.
  const auto r = on_small_disk(dir / "disk", "4k",
                               app_path("sag_fit") + " fit " + csv +
                                   " --factors size_mm,number --response v_op_rad_s --out "
                                   "$FULL/model.json --report $FULL/report.txt > /dev/null");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("model.json"), std::string::npos) << r.err;
  const std::string files = r.out.substr(r.out.find("--files--"));
  EXPECT_EQ(files.find("model.json"), std::string::npos) << files;
  EXPECT_EQ(files.find(".tmp."), std::string::npos) << files;
}

TEST(Faults, ADiskFullDuringASweepKeepsItsJournalWholeAndTheSameCommandGoesOn) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "cannot mount a tmpfs here (unshare -m)";
  TempDir dir;
  const std::string small = std::string(SAGMILL_TEST_INTEGRATION_DATA) + "/sweep-small.toml";
  // Room for the plan and a journal line or two, not for every case and the tables.
  const auto r = on_small_disk(
      dir / "disk", "12k",
      app_path("sag_sweep") + " run " + small + " --out $FULL/s --threads 1 --no-plots --quiet" +
          "; rc=$?; cp -r $FULL/s " + (dir / "copy").string() + "; exit $rc");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  const std::string files = r.out.substr(r.out.find("--files--"));
  EXPECT_EQ(files.find(".tmp."), std::string::npos) << files;
  // On a disk with room, the same command continues the journal and finishes.
  const auto again = run_command(app_path("sag_sweep") + " run " + small + " --out " +
                                 (dir / "copy").string() + " --threads 1 --no-plots --quiet");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(fs::exists(dir / "copy" / "optimal_speeds.csv"));
}

}  // namespace
