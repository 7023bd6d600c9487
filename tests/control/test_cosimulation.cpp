// The co-simulation's coupling (cosimulation.hpp) with the analytic stand-in for the DEM
// charge (curve_charge.hpp): against the same scenario integrated by CVODE alone, within
// the bound the one-interval lag gives, first order in the interval; the load step;
// checkpoint and resume bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "sagmill/control/cosimulation.hpp"
#include "sagmill/control/curve_charge.hpp"
#include "sagmill/control/metrics.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/data_path.hpp"

namespace {

using namespace sagmill::control;

const Scenario& shipped(const std::string& name) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, load_scenario(sagmill::io::find_data_file("scenarios/" + name))).first;
  return it->second;
}

struct Pair {
  SimulationResult ref;       // CVODE alone, the curve inside the right-hand side
  CoSimulationResult co;      // the curve as a charge, through the coupling
  double max_error = 0.0;     // max |ω_co − ω_ref| over the samples (rad/s)
  double lag_bound = 0.0;     // T_s TV(T_L) / J (rad/s)
  double lag_estimate = 0.0;  // T_s max |T_L(t) − T_L(0)| / J (rad/s)
};

// The charge's step: the DEM's at the mill, one 44th of the interval (as the live slice's).
Pair run_pair(const Scenario& sc, double ts, double duration_s) {
  SimulationSetup setup = setup_for(sc, ControllerKind::kImproved);
  setup.controller.sample_period_s = ts;
  setup.duration_s = duration_s;
  Pair p;
  p.ref = simulate(setup);
  CoSimulationSetup cs;
  cs.drive = setup;
  cs.gear = sc.gear;
  cs.step_scale = setup.load.step_scale();
  cs.step_time_s = setup.load.disturbance_time();
  const double w_mill0 = sc.gear.mill_speed(setup.initial_speed / setup.motor.frame_factor());
  CurveCharge charge(sc.dem_load->curve, 0.0, ts / 44.0, w_mill0, 8.0);
  p.co = cosimulate(cs, charge);
  const auto& a = p.ref.series;
  const auto& b = p.co.drive.series;
  EXPECT_EQ(a.size(), b.size());
  double tv = 0.0, dev = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    p.max_error = std::max(p.max_error, std::abs(a.omega_m[i] - b.omega_m[i]));
    if (i > 0) tv += std::abs(a.torque_load[i] - a.torque_load[i - 1]);
    dev = std::max(dev, std::abs(a.torque_load[i] - a.torque_load[0]));
  }
  const double j = setup.motor.inertia_kg_m2;
  p.lag_bound = ts * tv / j;
  p.lag_estimate = ts * dev / j;
  return p;
}

// The tolerance, from the lag. The plant integrates over [t_k, t_k+1] the charge's mean
// torque over [t_k-1, t_k]: the torque of T_s earlier. Where the torque changes at dT/dt the
// load is off by T_s dT/dt, so the speed is off by (T_s / J)(T(t) − T(0)) with no feedback
// (at the current limit), at most T_s TV(T_L) / J over the run. The load's own slope feeds
// that back (dT/dω < 0 at the operating point: e^{|dT/dω| τ / J} = 1.3 over the 2 s at the
// limit) before the controller pulls both runs to the target: twice the bound covers it.
// The lag is also really there, and of one interval: the error is at least half the open
// loop's, and halves with the interval.
TEST(CoSimulation, AnAnalyticChargeFollowsTheCvodeOnlyRunWithinTheLagBound) {
  const auto& sc = shipped("mill-dem-step.toml");
  const Pair p = run_pair(sc, 1e-3, 8.0);
  ASSERT_GT(p.lag_bound, 0.0);
  EXPECT_LE(p.max_error, 2.0 * p.lag_bound);
  EXPECT_GE(p.max_error, 0.5 * p.lag_estimate);
  // Both settle alike: the change of target is 3.75 rad/s, the error 10⁻³ rad/s.
  const auto ma = compute_metrics(p.ref.series, sc.metrics);
  const auto mb = compute_metrics(p.co.drive.series, sc.metrics);
  EXPECT_NEAR(ma.settling_time_s, mb.settling_time_s, 2e-3);
  // The energies the load took, and the charge's own work, agree to the lag's share.
  EXPECT_NEAR(p.co.drive.load_energy_j, p.ref.load_energy_j, 1e-3 * p.ref.load_energy_j);
  const Pair h = run_pair(sc, 5e-4, 8.0);
  EXPECT_LE(h.max_error, 2.0 * h.lag_bound);
  const double order = p.max_error / h.max_error;
  EXPECT_GT(order, 1.6);  // first order in the interval
  EXPECT_LT(order, 2.4);
  // The work the charge took in its own steps is the work the plant's load took at the
  // motor less the gear's loss (driving: T_motor = T_mill / (n η)), up to the lag's share.
  EXPECT_NEAR(p.co.charge_energy_j / sc.gear.efficiency, p.co.drive.load_energy_j,
              1e-3 * std::abs(p.co.drive.load_energy_j));
  // Every interval took the charge's 44 steps.
  EXPECT_EQ(p.co.charge_steps, 44u * p.co.intervals);
}

// A load step (the charge's torque × 1.1 at 5 s) goes through the coupling at its instant.
TEST(CoSimulation, ALoadStepReachesThePlantAtItsInstant) {
  const auto& sc = shipped("mill-dem-disturbance.toml");
  const Pair p = run_pair(sc, 1e-3, 7.0);
  EXPECT_LE(p.max_error, 2.0 * p.lag_bound);
  const auto ma = compute_metrics(p.ref.series, sc.metrics);
  const auto mb = compute_metrics(p.co.drive.series, sc.metrics);
  ASSERT_GT(ma.disturbance_dip, 1e-3);
  EXPECT_NEAR(mb.disturbance_dip, ma.disturbance_dip, 0.01 * ma.disturbance_dip);
  // The held torque jumps by the step at 5 s and not before.
  const auto& s = p.co.drive.series;
  const std::size_t k = 5000;
  ASSERT_NEAR(s.t[k], 5.0, 1e-9);
  EXPECT_NEAR(s.torque_load[k] / s.torque_load[k - 1], 1.1, 1e-3);
  EXPECT_NEAR(s.torque_load[k - 1] / s.torque_load[k - 2], 1.0, 1e-4);
}

// Stopped at a checkpoint and resumed into a new charge, the run is the same bit for bit.
TEST(CoSimulation, ResumingFromACheckpointGivesTheSameBits) {
  const auto& sc = shipped("mill-dem-step.toml");
  SimulationSetup setup = setup_for(sc, ControllerKind::kPi);
  setup.duration_s = 3.0;
  CoSimulationSetup cs;
  cs.drive = setup;
  cs.gear = sc.gear;
  const double w0 = sc.gear.mill_speed(setup.initial_speed);
  auto charge = [&] { return CurveCharge(sc.dem_load->curve, 0.5, 1e-3 / 44.0, w0, 8.0); };
  CoSimulationOptions o;
  o.base.metrics = &sc.metrics;
  CurveCharge whole_charge = charge();
  const auto whole = cosimulate(cs, whole_charge, o);

  std::vector<std::string> written;
  o.checkpoint_interval_s = 0.7;
  o.write_checkpoint = [&](sagmill::io::CheckpointFile& f) { written.push_back(f.serialize()); };
  int asked = 0;
  o.stop = [&] { return ++asked == 1500; };  // a stop request at t = 1.5 s
  CurveCharge first_charge = charge();
  const auto first = cosimulate(cs, first_charge, o);
  ASSERT_TRUE(first.stopped);
  ASSERT_EQ(written.size(), 3u);  // 0.7 s, 1.4 s and the stop at 1.5 s
  const auto ckpt = sagmill::io::CheckpointFile::parse(written.back(), "test");
  EXPECT_DOUBLE_EQ(ckpt.get_f64("cosim.t"), 1.5);
  o.stop = nullptr;
  o.write_checkpoint = nullptr;
  CurveCharge resumed_charge = charge();
  resumed_charge.restore_state(ckpt);
  const auto resumed = cosimulate(cs, resumed_charge, o, &ckpt);
  ASSERT_TRUE(resumed.resumed);
  const auto& a = whole.drive.series;
  const auto& b = resumed.drive.series;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.omega_m[i], b.omega_m[i]) << i;
    ASSERT_EQ(a.iq[i], b.iq[i]) << i;
    ASSERT_EQ(a.torque_load[i], b.torque_load[i]) << i;
    ASSERT_EQ(whole.charge_torque_mill_n_m[i], resumed.charge_torque_mill_n_m[i]) << i;
  }
  EXPECT_EQ(whole.drive.motor_energy_j, resumed.drive.motor_energy_j);
  EXPECT_EQ(whole.charge_energy_j, resumed.charge_energy_j);
  EXPECT_EQ(whole.charge_steps, resumed.charge_steps);
  EXPECT_EQ(whole.drive.metrics->itae, resumed.drive.metrics->itae);
  EXPECT_EQ(whole.drive.metrics->settling_time_s, resumed.drive.metrics->settling_time_s);
  EXPECT_EQ(whole.drive.stats.steps, resumed.drive.stats.steps);
}

}  // namespace
