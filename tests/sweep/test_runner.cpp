// The in-process runner: `jobs` cases at a time on threads of one process record the same
// results as one case at a time (a case's result depends only on the case, never on the
// thread it ran on or how many OpenMP threads it had). Also the ThreadSanitizer's view of
// the runner's pool (scripts/run-sanitizers.sh).
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "sagmill/sweep/journal.hpp"
#include "sagmill/sweep/sweep_config.hpp"
#include "sagmill/sweep/sweep_runner.hpp"
#include "sagmill/sweep/tables.hpp"
#include "test_support.hpp"

namespace sagmill::sweep {
namespace {

const std::string kSmall = std::string(SAGMILL_TEST_INTEGRATION_DATA) + "/sweep-small.toml";

// The tiny sweep shortened further: two or three cases of three speeds, a few tenths of a second
// each.
SweepConfig short_sweep() {
  SweepConfig c = read_sweep_config(kSmall);
  c.speeds_rad_s = {3.0, 3.6, 4.2};  // the fewest a quadratic fit takes
  c.ladder.spinup_s = 0.2;
  c.ladder.transient_s = 0.1;
  c.ladder.average_s = 0.2;
  return c;
}

TEST(SweepRunner, TwoJobsRecordTheSameResultsAsOne) {
  const SweepConfig c = short_sweep();
  std::vector<Case> cases = plan_cases(c);
  cases.resize(2);
  sagmill::test::TempDir dir;
  const int threads = omp_get_max_threads();

  Journal serial = Journal::open(dir / "serial.jsonl", c.config_hash);
  const RunnerSummary one = run_cases(c, cases, serial, {}, 1);
  omp_set_num_threads(std::max(2, threads));  // two jobs of at least one thread each
  Journal pooled = Journal::open(dir / "pooled.jsonl", c.config_hash);
  std::size_t recorded = 0;
  RunnerEvents events;
  events.recorded = [&](const CaseResult&, std::size_t, std::size_t) { ++recorded; };
  const RunnerSummary two = run_cases(c, cases, pooled, events, 2);
  omp_set_num_threads(threads);

  EXPECT_EQ(one.run, 2u);
  EXPECT_EQ(two.run, 2u);
  EXPECT_EQ(recorded, 2u);
  EXPECT_EQ(two.failed, 0u);
  ASSERT_EQ(pooled.cases().size(), 2u);
  for (const auto& r : pooled.cases()) {
    ASSERT_NE(r.status, CaseStatus::failed) << r.reason;  // edge is a result too
    ASSERT_EQ(r.points.size(), 3u);
  }
  // The tables are in plan order, so the same results are the same bytes.
  EXPECT_EQ(nz_curves_csv(serial.cases(), c.config_hash),
            nz_curves_csv(pooled.cases(), c.config_hash));
  EXPECT_EQ(optimal_speeds_csv(serial.cases(), c.config_hash),
            optimal_speeds_csv(pooled.cases(), c.config_hash));

  // A second run over the same journal finds every case recorded and runs none.
  const RunnerSummary again = run_cases(c, cases, pooled, {}, 2);
  EXPECT_EQ(again.already_done, 2u);
  EXPECT_EQ(again.run, 0u);
}

TEST(SweepRunner, AStopRequestEndsEveryJobAndRecordsNoHalfCase) {
  const SweepConfig c = short_sweep();
  std::vector<Case> cases = plan_cases(c);
  sagmill::test::TempDir dir;
  Journal journal = Journal::open(dir / "journal.jsonl", c.config_hash);
  RunnerEvents events;
  std::atomic<std::size_t> samples{0};  // stop_requested is asked outside the lock
  events.sampling = [&](const Case&, double, double) { ++samples; };
  events.stop_requested = [&] { return samples > 6; };
  const RunnerSummary s = run_cases(c, cases, journal, events, 2);
  EXPECT_TRUE(s.interrupted);
  EXPECT_LT(s.run, cases.size());
  EXPECT_EQ(journal.cases().size(), s.run);
  for (const auto& r : journal.cases())
    EXPECT_EQ(r.points.size(), 3u);
}

}  // namespace
}  // namespace sagmill::sweep
