// The run protocol as a library (dem::MillRun): the same steps as sag_dem, resumable bit for
// bit from its own checkpoint, and warm restarts that discard exactly the transient asked.
#include <gtest/gtest.h>

#include <cstring>

#include "mill_test_util.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

RunProtocol short_protocol() {
  RunProtocol p;
  p.max_time_s = 1.2;
  p.average_s = 0.5;
  p.sample_interval_s = 0.01;
  p.steady.window_s = 0.2;
  p.steady.windows = 3;
  p.steady.relative_tolerance = 0.15;
  return p;
}

MillSpec turning_mill() {
  MillSpec s = test::small_mill(120);
  s.speed = OmegaSchedule::constant(3.5);
  return s;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(MillRun, ResumedFromItsCheckpointGivesTheSameResultBitForBit) {
  MillRun a(turning_mill(), ProbeSettings{}, short_protocol());
  a.fill();
  while (!a.advance_sample()) {
  }
  const MillRunResult ra = a.result();

  MillRun b(turning_mill(), ProbeSettings{}, short_protocol());
  b.fill();
  for (int k = 0; k < 37; ++k)
    ASSERT_FALSE(b.advance_sample());
  io::CheckpointFile f;
  b.save(f, "run");
  const io::CheckpointFile g = io::CheckpointFile::parse(f.serialize(), "memory");
  MillRun c(turning_mill(), ProbeSettings{}, short_protocol());
  c.restore(g, "run");
  EXPECT_FALSE(c.done());
  while (!c.advance_sample()) {
  }
  const MillRunResult rc = c.result();
  EXPECT_TRUE(same_bits(ra.nz_all.mean, rc.nz_all.mean));
  EXPECT_TRUE(same_bits(ra.power_w.mean, rc.power_w.mean));
  EXPECT_TRUE(same_bits(ra.power_w.standard_error, rc.power_w.standard_error));
  EXPECT_TRUE(same_bits(ra.average_start_s, rc.average_start_s));
  EXPECT_EQ(ra.average_samples, rc.average_samples);
  EXPECT_EQ(a.series().size(), c.series().size());
  EXPECT_GT(ra.power_w.mean, 0.0);  // the drum lifts the charge
}

TEST(MillRun, AWarmRestartDiscardsExactlyTheTransientAndAveragesTheWindow) {
  MillRun run(turning_mill(), ProbeSettings{}, short_protocol());
  run.fill();
  while (!run.advance_sample()) {
  }
  const double t0 = run.time_s();
  RunProtocol warm = short_protocol();
  warm.min_settle_s = 0.3;
  warm.average_s = 0.4;
  warm.max_time_s = 0.7;
  run.restart_at(2.5, warm);
  EXPECT_FALSE(run.done());
  EXPECT_FALSE(run.averaging());
  while (!run.advance_sample()) {
  }
  const MillRunResult r = run.result();
  const double dt = run.mill().simulation().time_step();
  EXPECT_EQ(r.omega_rad_s, 2.5);
  // Averaging began at the first sample at or after the transient, and lasted the window.
  EXPECT_GE(r.average_start_s - t0, 0.3 - 0.5 * dt);
  EXPECT_LT(r.average_start_s - t0, 0.3 + 0.01 + dt);
  EXPECT_NEAR(r.average_end_s - r.average_start_s, 0.4, 0.01 + dt);
  EXPECT_NEAR(static_cast<double>(r.average_samples), 40.0, 1.0);
}

TEST(MillRun, AProtocolThatCannotFitItsWindowIsRefused) {
  RunProtocol p = short_protocol();
  p.average_s = 2.0;  // longer than max_time_s
  EXPECT_THROW(MillRun(turning_mill(), ProbeSettings{}, p), InputError);
  p = short_protocol();
  p.min_settle_s = 1.0;  // 1.0 + 0.5 > 1.2
  EXPECT_THROW(MillRun(turning_mill(), ProbeSettings{}, p), InputError);
  p = short_protocol();
  p.sample_interval_s = 0.0;
  EXPECT_THROW(MillRun(turning_mill(), ProbeSettings{}, p), InputError);
}

}  // namespace
}  // namespace sagmill::dem
