// Closed-loop behaviour: convergence of every controller, the improved law against the
// traditional one, the sliding-mode closed form, chattering and disturbance recovery.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sagmill/control/metrics.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/io/data_path.hpp"

namespace {

using namespace sagmill::control;

SimulationSetup paper_setup(ControllerKind kind, double initial, double target) {
  SimulationSetup s;  // defaults: the paper's motor, k = 5, epsilon = 0.1, c = 10, 10 kHz
  s.controller.kind = kind;
  s.controller.pi = design_pi(s.motor.model_gain(), 40.0);
  s.initial_speed = initial;
  s.target_speed = target;
  s.duration_s = 2.0;
  s.solver.rel_tol = 1e-6;
  s.solver.abs_tol = 1e-8;
  return s;
}

TEST(ClosedLoop, EveryControllerConvergesFromAboveAndBelow) {
  const double target = 30.0 * 1.6019;
  for (auto mode : {CurrentMode::kIdeal, CurrentMode::kPiLoop}) {
    for (auto kind : {ControllerKind::kTraditional, ControllerKind::kImproved,
                      ControllerKind::kBoundaryLayer, ControllerKind::kPi}) {
      for (double w0 : {0.0, 20.0, 70.0, 95.0}) {
        auto s = paper_setup(kind, w0, target);
        s.current_loop.mode = mode;
        const auto r = simulate(s);
        const auto m = compute_metrics(r.series, MetricsOptions{});
        const std::string what = to_string(kind) + " from " + std::to_string(w0) +
                                 (mode == CurrentMode::kIdeal ? " ideal" : " pi-current");
        EXPECT_TRUE(std::isfinite(m.settling_time_s)) << what;
        EXPECT_LT(std::abs(r.series.speed.back() - target), 0.002 * target) << what;
        EXPECT_LT(m.overshoot_pct, 20.0) << what;
      }
    }
  }
}

TEST(ClosedLoop, ImprovedLawIsNeverSlowerThanTraditionalWithThePaperGains) {
  const double target = 30.0 * 1.6075;
  for (double w0 = 0.0; w0 <= 100.0; w0 += 10.0) {
    if (std::abs(w0 - target) < 0.02 * target) continue;
    const auto imp = compute_metrics(
        simulate(paper_setup(ControllerKind::kImproved, w0, target)).series, MetricsOptions{});
    const auto trad = compute_metrics(
        simulate(paper_setup(ControllerKind::kTraditional, w0, target)).series, MetricsOptions{});
    ASSERT_TRUE(std::isfinite(imp.settling_time_s) && std::isfinite(trad.settling_time_s));
    EXPECT_LE(imp.settling_time_s, trad.settling_time_s) << "from " << w0;
  }
}

TEST(ClosedLoop, TraditionalLawFollowsTheSlidingModeClosedForm) {
  // With epsilon -> 0 the traditional law is ds/dt = -k s; from a steady start
  // (x2(0) = 0) the error is x1(t) = X (c e^{-kt} - k e^{-ct}) / (c - k).
  auto s = paper_setup(ControllerKind::kTraditional, 20.0, 48.0);
  s.controller.smc.epsilon = 1e-12;
  s.controller.sample_period_s = 1e-5;
  s.duration_s = 1.5;
  s.motor.current_limit_a = 1e3;
  const auto r = simulate(s);
  const double X = 28.0, c = s.controller.smc.c, k = s.controller.smc.k;
  double worst = 0.0;
  for (std::size_t i = 0; i < r.series.size(); i += 1000) {
    const double t = r.series.t[i];
    const double x1 = X * (c * std::exp(-k * t) - k * std::exp(-c * t)) / (c - k);
    worst = std::max(worst, std::abs((48.0 - r.series.speed[i]) - x1));
  }
  EXPECT_LT(worst, 1e-3 * X);
}

TEST(ClosedLoop, ControlledSpeedResponseDoesNotDependOnTheSpeedFrame) {
  auto e = paper_setup(ControllerKind::kImproved, 10.0, 45.0);
  auto m = e;
  m.motor.frame = SpeedFrame::kMechanical;
  const auto re = simulate(e), rm = simulate(m);
  ASSERT_EQ(re.series.size(), rm.series.size());
  for (std::size_t i = 0; i < re.series.size(); i += 97) {
    EXPECT_NEAR(re.series.speed[i], rm.series.speed[i], 1e-6);
    // i_q scales with 1/kappa: the electrical frame needs p times less current.
    EXPECT_NEAR(re.series.iq[i] * 4.0, rm.series.iq[i], 1e-6);
  }
}

TEST(PaperScenarios, SteadyStateChatteringIsBelowATenthOfARadPerSecond) {
  for (const char* name : {"paper-low-speed", "paper-high-speed", "paper-start",
                           "paper-disturbance", "paper-comparison"}) {
    const auto sc =
        load_scenario(sagmill::io::find_data_file(std::string("scenarios/") + name + ".toml"));
    for (auto kind : sc.controllers) {
      const auto m = compute_metrics(simulate(setup_for(sc, kind)).series, sc.metrics);
      EXPECT_LT(m.chattering_pp, 0.1) << name << " " << to_string(kind);
      EXPECT_LT(std::abs(m.steady_state_error), 0.1) << name << " " << to_string(kind);
    }
  }
}

TEST(MillDrive, CurrentLoopAndSpeedDependentLoadReachTheEquilibrium) {
  // The shipped mill drive (DEM load, computed inertia, sized motor, PI current loop), from
  // 95 % of its target: its start from rest takes a minute of simulated time.
  const auto sc = load_scenario(sagmill::io::find_data_file("scenarios/mill-drive.toml"));
  ASSERT_EQ(sc.setup.load.kind(), LoadKind::kMillCurve);
  for (auto kind : sc.controllers) {
    auto setup = setup_for(sc, kind);
    setup.initial_speed = 0.95 * setup.target_speed;
    setup.duration_s = 6.0;
    const auto r = simulate(setup);
    const double w = sc.setup.target_speed;  // mechanical frame
    // Equilibrium J dw/dt = 0: T_e = T_L(w) + B w, and i_d -> 0 under the current loop.
    const double te = sc.setup.load.torque(0.0, w) + sc.setup.motor.viscous_friction_n_m_s * w;
    EXPECT_NEAR(r.series.speed.back(), w, 0.002 * w) << to_string(kind);
    EXPECT_NEAR(r.series.torque_e.back(), te, 1e-3 * te) << to_string(kind);
    EXPECT_NEAR(r.series.id.back(), 0.0, 1e-3 * sc.setup.motor.current_limit_a) << to_string(kind);
    EXPECT_NEAR(r.series.iq.back(), r.series.iq_ref.back(), 1e-3 * sc.setup.motor.current_limit_a)
        << to_string(kind);
  }
}

TEST(PaperScenarios, SpeedRecoversAfterTheStepDisturbance) {
  const auto sc = load_scenario(sagmill::io::find_data_file("scenarios/paper-disturbance.toml"));
  ASSERT_EQ(sc.metrics.disturbance_time_s, 1.0);
  for (auto kind : sc.controllers) {
    const auto r = simulate(setup_for(sc, kind));
    const auto m = compute_metrics(r.series, sc.metrics);
    const double band = sc.metrics.recovery_band_fraction * sc.setup.target_speed;
    EXPECT_GT(m.disturbance_dip, 10.0 * band) << to_string(kind);  // the step was felt
    ASSERT_TRUE(std::isfinite(m.recovery_time_s)) << to_string(kind);
    EXPECT_LT(m.recovery_time_s, sc.setup.duration_s - 1.0);
    EXPECT_LT(std::abs(r.series.speed.back() - sc.setup.target_speed), band);
    // The controller carries the load at the end: T_e = T_L.
    EXPECT_NEAR(r.series.torque_e.back(), 0.5, 0.01);
  }
}

}  // namespace
