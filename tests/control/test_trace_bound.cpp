// A run's trace is bounded (every k-th sample and the last) while its metrics stay those of
// every sample; tune refuses algorithms that need a gradient (issue 18).
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/control/metrics.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/control/tuning.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::control;

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

Scenario paper_start(double duration) {
  ScenarioOverrides ov;
  ov.duration_s = duration;
  ov.controller = "improved";
  return load_scenario(sagmill::test::data_path("scenarios/paper-start.toml"), ov);
}

TEST(TraceBound, DecimatedTracesKeepTheEndsAndTheMetricsOfEverySample) {
  const Scenario sc = paper_start(0.5);
  const auto setup = setup_for(sc, sc.controllers.front());
  const auto full = simulate(setup);
  ASSERT_EQ(full.series.size(), 5001u);
  const Metrics expected = compute_metrics(full.series, sc.metrics);
  SimulationOptions o;
  o.metrics = &sc.metrics;
  o.max_trace_rows = 101;
  std::size_t calls = 0;
  o.progress = [&](double t, double d) {
    ++calls;
    EXPECT_LE(t, d + 1e-12);
  };
  const auto small = simulate(setup, o);
  EXPECT_EQ(calls, 5001u);
  EXPECT_EQ(small.trace_stride, 50u);
  ASSERT_EQ(small.series.size(), 101u);
  EXPECT_EQ(small.series.t.front(), 0.0);
  EXPECT_EQ(small.series.t.back(), full.series.t.back());
  EXPECT_EQ(small.series.speed[1], full.series.speed[50]);
  EXPECT_EQ(small.series.speed.back(), full.series.speed.back());
  ASSERT_TRUE(small.metrics);
  const Metrics& m = *small.metrics;
  for (const auto& [a, b] : {std::pair{m.rise_time_s, expected.rise_time_s},
                             {m.settling_time_s, expected.settling_time_s},
                             {m.overshoot_pct, expected.overshoot_pct},
                             {m.steady_state_error, expected.steady_state_error},
                             {m.chattering_pp, expected.chattering_pp},
                             {m.iq_ripple_pp, expected.iq_ripple_pp},
                             {m.iae, expected.iae},
                             {m.ise, expected.ise},
                             {m.itae, expected.itae},
                             {m.control_effort, expected.control_effort},
                             {m.peak_iq, expected.peak_iq},
                             {m.recovery_time_s, expected.recovery_time_s}}) {
    EXPECT_TRUE(same(a, b)) << a << " vs " << b;
  }
  // A trace of 2 rows: the first and the last sample.
  o.max_trace_rows = 2;
  o.progress = {};
  const auto two = simulate(setup, o);
  ASSERT_EQ(two.series.size(), 2u);
  EXPECT_EQ(two.series.t.back(), full.series.t.back());
  o.max_trace_rows = 1;
  EXPECT_THROW(simulate(setup, o), sagmill::InputError);
}

TEST(TraceBound, MetricsOfADisturbedRunAreTheSameStreamedOrStored) {
  ScenarioOverrides ov;
  ov.controller = "improved";
  ov.duration_s = 1.5;
  const Scenario sc =
      load_scenario(sagmill::test::data_path("scenarios/paper-disturbance.toml"), ov);
  ASSERT_GE(sc.metrics.disturbance_time_s, 0.0);
  const auto setup = setup_for(sc, sc.controllers.front());
  const Metrics stored = compute_metrics(simulate(setup).series, sc.metrics);
  SimulationOptions o;
  o.metrics = &sc.metrics;
  o.max_trace_rows = 2;
  const Metrics streamed = *simulate(setup, o).metrics;
  EXPECT_TRUE(same(stored.recovery_time_s, streamed.recovery_time_s));
  EXPECT_TRUE(same(stored.disturbance_dip, streamed.disturbance_dip));
  EXPECT_TRUE(same(stored.settling_time_s, streamed.settling_time_s));
  EXPECT_TRUE(same(stored.itae, streamed.itae));
  EXPECT_TRUE(std::isfinite(streamed.disturbance_dip));
}

TEST(Tune, AGradientBasedAlgorithmIsRefusedWithTheAllowedOnes) {
  const Scenario sc = paper_start(0.1);
  TuneOptions o;
  o.algorithm = "LD_LBFGS";
  const std::string e = sagmill::test::error_of(
      [&] { tune_smc(setup_for(sc, sc.controllers.front()), sc.metrics, o); });
  EXPECT_NE(e.find("gradient"), std::string::npos) << e;
  for (const auto& a : tune_algorithms())
    EXPECT_NE(e.find(a), std::string::npos) << a << ": " << e;
  o.algorithm = "LN_NOSUCH";
  EXPECT_THROW(tune_smc(setup_for(sc, sc.controllers.front()), sc.metrics, o), sagmill::InputError);
}

}  // namespace
