// sag_sweep run as a user runs it, on the tiny sweep of data/sweep-small.toml (a Φ1 m drum,
// 2 sizes × 2 numbers, 5 speeds, seconds per case): a sweep killed with SIGKILL and started
// again, shards merged, MPI ranks and the documented Slurm array script all give tables
// byte-identical to one uninterrupted serial run; bad input is refused with the file and
// key named, exit 2 and nothing written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "sagmill/io/atomic_file.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using sagmill::test::app_path;
using sagmill::test::run_command;
using sagmill::test::TempDir;

const std::string kData = SAGMILL_TEST_INTEGRATION_DATA;
const std::string kSmall = kData + "/sweep-small.toml";

std::string read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string sweep(const std::string& args) {
  return app_path("sag_sweep") + " " + args;
}

std::size_t lines_of(const fs::path& p) {
  const std::string t = read(p);
  std::size_t n = 0;
  for (char c : t)
    n += c == '\n';
  return n;
}

// The uninterrupted serial run every other way of running is compared with (once).
const fs::path& reference() {
  static std::mutex m;
  static TempDir dir;
  static bool done = false;
  std::lock_guard<std::mutex> lock(m);
  if (!done) {
    const auto r = run_command(
        sweep("run " + kSmall + " --out " + (dir / "ref").string() + " --threads 2 --no-plots"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    done = true;
  }
  static const fs::path ref = dir / "ref";
  return ref;
}

void expect_same_tables(const fs::path& a, const fs::path& b) {
  for (const char* f : {"optimal_speeds.csv", "nz_curves.csv"}) {
    const std::string ta = read(a / f), tb = read(b / f);
    EXPECT_FALSE(ta.empty()) << a / f;
    EXPECT_EQ(ta, tb) << f << " differs between " << a << " and " << b;
  }
}

TEST(SagSweep, TheReferenceRunRecordsEveryCaseWithItsCurve) {
  const fs::path& ref = reference();
  EXPECT_EQ(lines_of(ref / "journal.jsonl"), 1u + 4u);  // header + 4 cases
  const std::string curves = read(ref / "nz_curves.csv");
  std::size_t rows = 0;
  std::istringstream s(curves);
  for (std::string line; std::getline(s, line);)
    rows += !line.empty() && line[0] != '#';
  EXPECT_EQ(rows, 1u + 4u * 5u);  // header + 4 cases × 5 speeds
  const auto j = nlohmann::json::parse(read(ref / "sweep.json"));
  EXPECT_EQ(j["totals"]["recorded"], 4);
  EXPECT_EQ(j["totals"]["left"], 0);
  // Per case at least the spin-up and average of the first speed and the transient and
  // average of the other four (the fill comes on top).
  EXPECT_GT(j["totals"]["dem_seconds"].get<double>(), 4 * (0.8 + 0.4 + 4 * 0.6) - 1e-9);
  EXPECT_EQ(j["generator"]["tool"], "sag_sweep");
}

// SIGKILL at a moment when some cases are recorded and one is running; the second start
// repeats none of the recorded cases and loses none.
TEST(SagSweep, ASweepKilledWithSigkillAndStartedAgainGivesTheSameTables) {
  const fs::path& ref = reference();
  TempDir dir;
  const fs::path out = dir / "killed";
  const std::string cmd =
      sweep("run " + kSmall + " --out " + out.string() + " --threads 1 --no-plots --quiet");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > /dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for two recorded cases (header + 2 lines), then kill in the middle of the third.
  bool killed = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (fs::exists(out / "journal.jsonl") && lines_of(out / "journal.jsonl") >= 3) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      killed = kill(pid, SIGKILL) == 0;
      break;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) break;  // finished before we could kill it
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(killed && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the sweep was not killed part way";
  const std::size_t recorded = lines_of(out / "journal.jsonl") - 1;
  ASSERT_GE(recorded, 2u);
  ASSERT_LT(recorded, 4u) << "killed too late: every case was already recorded";

  const auto r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("were already done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::to_string(recorded) + " were already done"), std::string::npos)
      << r.out;
  EXPECT_EQ(lines_of(out / "journal.jsonl"), 1u + 4u);  // nothing repeated, nothing lost
  expect_same_tables(ref, out);
}

TEST(SagSweep, ShardsMergedGiveTheSameTablesAsOneRun) {
  const fs::path& ref = reference();
  TempDir dir;
  std::string shards;
  for (int i = 1; i <= 3; ++i) {
    const fs::path out = dir / ("shard-" + std::to_string(i));
    const auto r = run_command(sweep("run " + kSmall + " --shard " + std::to_string(i) +
                                     "/3 --out " + out.string() + " --threads 1 --no-plots"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    shards += " " + out.string();
  }
  // Round robin: shard 1 has cases 0 and 3, shards 2 and 3 one each.
  EXPECT_EQ(lines_of(dir / "shard-1" / "journal.jsonl"), 1u + 2u);
  EXPECT_EQ(lines_of(dir / "shard-2" / "journal.jsonl"), 1u + 1u);
  const auto m =
      run_command(sweep("merge" + shards + " --out " + (dir / "merged").string() + " --no-plots"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_same_tables(ref, dir / "merged");
  const auto st = run_command(sweep("status " + (dir / "merged").string() + " --json"));
  ASSERT_EQ(st.exit_code, 0) << st.err;
  const auto j = nlohmann::json::parse(st.out);
  EXPECT_EQ(j["totals"]["recorded"], 4);
  EXPECT_EQ(j["left"].size(), 0u);
}

TEST(SagSweep, MergeRefusesShardsOfAnotherConfig) {
  TempDir dir;
  const fs::path cfg = dir / "other.toml";
  std::string text = read(kSmall);
  text.replace(text.find("seed = 5"), 8, "seed = 6");
  text.replace(text.find("sweep-small-dem.toml"), 20, kData + "/sweep-small-dem.toml");
  sagmill::io::write_file_atomically(cfg, text);
  const auto a = run_command(sweep("run " + kSmall + " --shard 2/4 --out " + (dir / "a").string() +
                                   " --threads 1 --no-plots"));
  const auto b = run_command(sweep("run " + cfg.string() + " --shard 3/4 --out " +
                                   (dir / "b").string() + " --threads 1 --no-plots"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto m = run_command(sweep("merge " + (dir / "a").string() + " " + (dir / "b").string() +
                                   " --out " + (dir / "m").string()));
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_NE(m.err.find("config"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(dir / "m"));
  // Nor may another shard of the same sweep write into a shard's folder.
  const auto d = run_command(sweep("run " + kSmall + " --shard 1/4 --out " + (dir / "a").string() +
                                   " --threads 1 --no-plots"));
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find("holds shard 2/4"), std::string::npos) << d.err;
  // Nor may a run continue in a folder of another config.
  const auto c = run_command(sweep("run " + cfg.string() + " --shard 2/4 --out " +
                                   (dir / "a").string() + " --threads 1 --no-plots"));
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("another config"), std::string::npos) << c.err;
}

// The Slurm array script of docs/hpc.md, run as Slurm would run its tasks (the environment
// Slurm sets), then merged as the doc says.
TEST(SagSweep, TheDocumentedSlurmArrayScriptRunsAndMerges) {
  const fs::path& ref = reference();
  TempDir dir;
  const std::string script = std::string(SAGMILL_TEST_SOURCE_DIR) + "/scripts/hpc/slurm-array.sh";
  for (int task = 1; task <= 3; ++task) {
    const auto r = run_command(
        "SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
        " SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1 SAGMILL_SWEEP=" + app_path("sag_sweep") +
        " bash " + script + " " + kSmall + " " + (dir / "res").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::string shards;
  for (int task = 1; task <= 3; ++task)
    shards += " " + (dir / "res" / ("shard-" + std::to_string(task) + "-of-3")).string();
  const auto m = run_command(
      sweep("merge" + shards + " --out " + (dir / "res" / "merged").string() + " --no-plots"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expect_same_tables(ref, dir / "res" / "merged");
  // Outside an array job the script says so instead of running a whole sweep.
  const auto bad = run_command("env -u SLURM_ARRAY_TASK_ID bash " + script + " " + kSmall + " " +
                               (dir / "x").string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "x"));
}

#ifdef SAGMILL_TEST_MPIEXEC
TEST(SagSweep, TwoMpiRanksGiveTheSameTablesAsASerialRun) {
  const fs::path& ref = reference();
  TempDir dir;
  const auto r = run_command(
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
      std::string(SAGMILL_TEST_MPIEXEC) + " --oversubscribe -np 2 " +
      sweep("run " + kSmall + " --mpi --threads 1 --no-plots --out " + (dir / "mpi").string()));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 MPI ranks"), std::string::npos) << r.out;
  // Rank 1 did run cases (rank 0 takes one at a time and hands out the rest).
  EXPECT_EQ(r.out.find("0 of the 4 cases run now came from ranks other than 0"), std::string::npos)
      << r.out;
  expect_same_tables(ref, dir / "mpi");
}
#endif

// A case that cannot run (a charge that does not fit the drum) is recorded as failed with its
// reason, the others run, and status lists it.
TEST(SagSweep, AFailedCaseIsRecordedWithItsReasonAndTheSweepGoesOn) {
  TempDir dir;
  std::string text = read(kSmall);
  text.replace(text.find("values = [200, 260]"), 19, "values = [200, 90000]");
  text.replace(text.find("values = [36.0, 40.0]"), 21, "values = [40.0]");
  text.replace(text.find("\"sweep-small-dem.toml\""), 22, "\"" + kData + "/sweep-small-dem.toml\"");
  const fs::path cfg = dir / "fails.toml";
  sagmill::io::write_file_atomically(cfg, text);
  const fs::path out = dir / "out";
  const auto r = run_command(
      sweep("run " + cfg.string() + " --out " + out.string() + " --threads 1 --no-plots"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 failed"), std::string::npos) << r.out;
  const std::string table = read(out / "optimal_speeds.csv");
  EXPECT_NE(table.find(",90000,"), std::string::npos);
  EXPECT_NE(table.find("failed"), std::string::npos);
  const auto st = run_command(sweep("status " + out.string() + " --json"));
  ASSERT_EQ(st.exit_code, 0) << st.err;
  const auto j = nlohmann::json::parse(st.out);
  EXPECT_EQ(j["totals"]["failed"], 1);
  ASSERT_EQ(j["failed"].size(), 1u);
  EXPECT_EQ(j["failed"][0]["case"], "size_mm=40,number=90000");
  EXPECT_NE(j["failed"][0]["reason"].get<std::string>().find("fit"), std::string::npos)
      << j["failed"][0]["reason"];
  EXPECT_EQ(j["totals"]["recorded"], 2);
}

// --- bad input ------------------------------------------------------------------------------

struct BadCase {
  std::string what;
  std::string from, to;  ///< replaced in sweep-small.toml
  std::string message;   ///< must appear in the error
};

TEST(SagSweep, EveryConfigErrorNamesTheFileAndTheKeyExits2AndWritesNothing) {
  const std::vector<BadCase> cases = {
      {"unknown key", "strategy = \"ladder\"", "strategy = \"ladder\"\nstratgey = 1", "stratgey"},
      {"bad strategy", "strategy = \"ladder\"", "strategy = \"fast\"", "sweep.strategy"},
      {"empty sizes", "values = [36.0, 40.0]", "values = []", "sweep.sizes_mm.values"},
      {"negative size", "values = [36.0, 40.0]", "values = [-36.0, 40.0]", "sweep.sizes_mm.values"},
      {"fractional number", "values = [200, 260]", "values = [200.5, 260]", "sweep.numbers"},
      {"list and range", "[sweep.numbers]\n", "[sweep.numbers]\nfrom = 1\n", "sweep.numbers"},
      {"range upside down", "from = 3.0\nto = 4.2", "from = 4.2\nto = 3.0",
       "sweep.speeds_rad_s.to"},
      {"two speeds", "from = 3.0\nto = 4.2\nstep = 0.3", "values = [3.0, 3.3]", "speeds_rad_s"},
      {"repeated speed", "from = 3.0\nto = 4.2\nstep = 0.3", "values = [3.0, 3.3, 3.3]", "repeats"},
      {"missing base", "config = \"sweep-small-dem.toml\"", "config = \"nothere.toml\"",
       "dem.config"},
      {"zero transient window", "average_s = 0.4\n\n[search]", "average_s = 0.0\n\n[search]",
       "ladder.average_s"},
      {"bad zone mode", "mode = \"follow_charge\"", "mode = \"moving\"", "dropping_zone.mode"},
      {"bad toml", "[sweep]", "[sweep", "bad.toml:6:7: TOML syntax error"},
  };
  for (const auto& c : cases) {
    TempDir dir;
    std::string text = read(kSmall);
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.what;
    text.replace(at, c.from.size(), c.to);
    // Keep the base config reachable from the temporary folder.
    const auto base = text.find("\"sweep-small-dem.toml\"");
    if (base != std::string::npos) text.replace(base, 22, "\"" + kData + "/sweep-small-dem.toml\"");
    const fs::path cfg = dir / "bad.toml";
    sagmill::io::write_file_atomically(cfg, text);
    const fs::path out = dir / "out";
    for (const char* sub : {"run", "plan"}) {
      const std::string args = std::string(sub) + " " + cfg.string() +
                               (std::string(sub) == "run" ? " --out " + out.string() : "");
      const auto r = run_command(sweep(args));
      EXPECT_EQ(r.exit_code, 2) << c.what << " (" << sub << "): " << r.err;
      EXPECT_NE(r.err.find(c.message), std::string::npos) << c.what << ": " << r.err;
      EXPECT_NE(r.err.find("bad.toml"), std::string::npos) << c.what << ": " << r.err;
      EXPECT_FALSE(fs::exists(out)) << c.what << ": something was written";
    }
  }
}

TEST(SagSweep, BadCommandLinesAreRefusedWithoutWriting) {
  TempDir dir;
  const fs::path out = dir / "out";
  for (const std::string& args : {"run " + kSmall + " --shard 0/3 --out " + out.string(),
                                  "run " + kSmall + " --shard 4/3 --out " + out.string(),
                                  "run " + kSmall + " --shard x --out " + out.string(),
                                  "run " + kSmall + " --strategy fastest --out " + out.string(),
                                  "status " + out.string(), "report " + out.string()}) {
    const auto r = run_command(sweep(args));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

// --- output folder, signals and exit codes (issue 18) -------------------------------------------

// SIGINT: the running case finishes or is dropped, the journal keeps every recorded one, and
// the exit code is 3 (interrupted); the same command continues.
TEST(SagSweep, AnInterruptedSweepExitsWith3AndTheSameCommandContinues) {
  const fs::path& ref = reference();
  TempDir dir;
  const fs::path out = dir / "int";
  const std::string cmd =
      sweep("run " + kSmall + " --out " + out.string() + " --threads 1 --no-plots --quiet");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > /dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  bool sent = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (fs::exists(out / "journal.jsonl") && lines_of(out / "journal.jsonl") >= 2) {
      sent = kill(pid, SIGINT) == 0;
      break;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(sent) << "the sweep finished before it could be interrupted";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  if (lines_of(out / "journal.jsonl") < 1u + 4u) {
    EXPECT_EQ(WEXITSTATUS(status), 3);
  }
  const auto r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_tables(ref, out);
}

TEST(SagSweep, TheOutputFolderPolicyHolds) {
  TempDir dir;
  fs::create_directories(dir / "cwd");
  // Not the current folder, not an empty path.
  auto r = run_command("cd " + (dir / "cwd").string() + " && " +
                       sweep("run " + kSmall + " --out . --no-plots"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("current folder"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "cwd"));
  r = run_command("cd " + (dir / "cwd").string() + " && " +
                  sweep("run " + kSmall + " --out '' --no-plots"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "cwd"));
  // A folder holding sweep outputs without a plan (another run's) is refused.
  sagmill::io::write_file_atomically(dir / "other" / "journal.jsonl", "{}\n");
  r = run_command(sweep("run " + kSmall + " --out " + (dir / "other").string() + " --no-plots"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("journal.jsonl"), std::string::npos) << r.err;
  // An unwritable folder: exit 2 with a clear message, before any case runs.
  sagmill::io::write_file_atomically(dir / "file", "x");
  r = run_command(
      sweep("run " + kSmall + " --out " + (dir / "file" / "o").string() + " --no-plots"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
}

TEST(SagSweep, ExitCodesFollowTheConvention) {
  EXPECT_EQ(run_command(sweep("--help")).exit_code, 0);
  EXPECT_EQ(run_command(sweep("--version")).exit_code, 0);
  EXPECT_EQ(run_command(sweep("")).exit_code, 2);
  TempDir dir;
  const auto r = run_command(sweep("plan " + dir.path().string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

}  // namespace
