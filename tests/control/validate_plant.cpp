// The CVODE-integrated plant against closed-form solutions and against a small-step
// classical Runge-Kutta reference.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sagmill/control/load_torque.hpp"
#include "sagmill/control/plant_integrator.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/control/speed_controller.hpp"

namespace {

using namespace sagmill::control;

SolverOptions tight() {
  SolverOptions o;
  o.rel_tol = 1e-10;
  o.abs_tol = 1e-10;
  return o;
}

// Classical RK4 on plant_derivative with a fixed step.
std::vector<double> rk4(const MotorParams& m, const PlantInput& in, const LoadTorque* load,
                        std::vector<double> y, double t0, double t1, int steps) {
  const std::size_t n = y.size();
  const double h = (t1 - t0) / steps;
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (int s = 0; s < steps; ++s) {
    const double t = t0 + s * h;
    plant_derivative(m, in, load, t, y.data(), k1.data());
    for (std::size_t i = 0; i < n; ++i)
      tmp[i] = y[i] + 0.5 * h * k1[i];
    plant_derivative(m, in, load, t + 0.5 * h, tmp.data(), k2.data());
    for (std::size_t i = 0; i < n; ++i)
      tmp[i] = y[i] + 0.5 * h * k2[i];
    plant_derivative(m, in, load, t + 0.5 * h, tmp.data(), k3.data());
    for (std::size_t i = 0; i < n; ++i)
      tmp[i] = y[i] + h * k3[i];
    plant_derivative(m, in, load, t + h, tmp.data(), k4.data());
    for (std::size_t i = 0; i < n; ++i)
      y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return y;
}

TEST(OpenLoopPlant, ConstantTorqueGivesALinearSpeed) {
  MotorParams m;
  const auto load = LoadTorque::constant(0.4);
  PlantIntegrator plant(m, CurrentMode::kIdeal, &load, tight(), 0.0, {5.0});
  PlantInput in;
  in.iq = 2.0;
  plant.set_input(in);
  const double accel = (1.5 * 4 * 0.2 * 2.0 - 0.4) / 0.01;  // (T_e - T_L) / J
  for (double t = 0.05; t <= 0.5 + 1e-12; t += 0.05) {
    plant.advance(t);
    EXPECT_NEAR(plant.state()[0], 5.0 + accel * t, 1e-8 * (5.0 + accel * t)) << t;
  }
  const auto st = plant.stats();
  EXPECT_GT(st.steps, 0);
  EXPECT_GT(st.rhs_evals, st.steps);
}

TEST(OpenLoopPlant, ViscousFrictionGivesAnExponential) {
  MotorParams m;
  m.viscous_friction_n_m_s = 0.005;
  const auto load = LoadTorque::constant(0.2);
  PlantIntegrator plant(m, CurrentMode::kIdeal, &load, tight(), 0.0, {3.0});
  PlantInput in;
  in.iq = 1.0;
  plant.set_input(in);
  const double w_inf = (1.2 * 1.0 - 0.2) / 0.005, tau = 0.01 / 0.005;
  for (double t = 0.25; t <= 5.0 + 1e-12; t += 0.25) {
    plant.advance(t);
    const double exact = w_inf + (3.0 - w_inf) * std::exp(-t / tau);
    EXPECT_NEAR(plant.state()[0], exact, 1e-7 * w_inf) << t;
  }
}

TEST(OpenLoopPlant, StatorCurrentRisesWithTheRlTimeConstant) {
  MotorParams m;
  m.inertia_kg_m2 = 1e6;  // rotor held (w stays ~0): L di_q/dt = v_q - R i_q
  PlantIntegrator plant(m, CurrentMode::kPiLoop, nullptr, tight(), 0.0, {0.0, 0.0, 0.0});
  PlantInput in;
  in.vq = 10.0;
  plant.set_input(in);
  const double tau = m.inductance_h / m.resistance_ohm, i_inf = 10.0 / m.resistance_ohm;
  for (double t = 0.001; t <= 0.01 + 1e-12; t += 0.001) {
    plant.advance(t);
    EXPECT_NEAR(plant.state()[1], i_inf * (1 - std::exp(-t / tau)), 1e-6 * i_inf) << t;
    EXPECT_NEAR(plant.state()[0], 0.0, 1e-6);
  }
}

TEST(OpenLoopPlant, CvodeMatchesSmallStepRk4WithCoupledDqDynamics) {
  MotorParams m;
  m.viscous_friction_n_m_s = 0.003;
  const auto load =
      LoadTorque::table(LoadKind::kTableSpeed, {0.0, 20.0, 40.0}, {0.0, 0.5, 2.0}, "test table");
  PlantInput in;
  in.mode = CurrentMode::kPiLoop;
  in.vd = -4.0;
  in.vq = 40.0;
  const std::vector<double> y0 = {0.0, 1.0, 10.0};
  PlantIntegrator plant(m, CurrentMode::kPiLoop, &load, tight(), 0.0, y0);
  plant.set_input(in);
  std::vector<double> ref = y0;
  double t_prev = 0.0;
  for (double t = 0.005; t <= 0.05 + 1e-12; t += 0.005) {
    plant.advance(t);
    ref = rk4(m, in, &load, ref, t_prev, t, 20000);
    t_prev = t;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(plant.state()[i], ref[i], 1e-6 * std::max(1.0, std::abs(ref[i])))
          << t << " " << i;
    }
  }
  EXPECT_GT(plant.state()[2], 10.5);  // the motor did accelerate: the test is not trivial
}

TEST(ClosedLoop, CvodeSimulationMatchesAnRk4ZeroOrderHoldLoop) {
  SimulationSetup s;
  s.controller.kind = ControllerKind::kImproved;
  s.load = LoadTorque::table(LoadKind::kTableSpeed, {0.0, 15.0}, {0.0, 0.3}, "test table");
  s.motor.viscous_friction_n_m_s = 0.002;
  s.target_speed = 48.0;
  s.initial_speed = 20.0;
  s.duration_s = 0.5;
  s.solver = tight();
  const auto r = simulate(s);

  // The same loop with RK4 substeps instead of CVODE.
  const auto cp = s.controller_params();
  SpeedController ctl(cp);
  const double kappa = s.motor.frame_factor();
  std::vector<double> y = {s.initial_speed / kappa};
  const double iq0 = (s.load.torque(0, y[0]) + 0.002 * y[0]) / s.motor.torque_constant();
  ctl.reset(s.initial_speed, iq0);
  PlantInput in;
  double max_diff = 0.0;
  const double ts = cp.sample_period_s;
  for (std::size_t k = 0; k + 1 < r.series.size(); ++k) {
    max_diff = std::max(max_diff, std::abs(kappa * y[0] - r.series.speed[k]));
    in.iq = ctl.update(s.target_speed, kappa * y[0]);
    y = rk4(s.motor, in, &s.load, y, k * ts, (k + 1) * ts, 10);
  }
  // The backward-difference derivative x2 = -(w_k - w_k-1)/T_s amplifies integration
  // differences by 1/T_s, so agreement is to ~1e-7 of the speed, not to the 1e-10 tolerance.
  EXPECT_LT(max_diff, 1e-5);
  EXPECT_GT(r.stats.steps, static_cast<long>(r.samples));
  EXPECT_EQ(r.stats.jac_evals > 0, true);
}

}  // namespace

namespace {

using namespace sagmill::control;

TEST(ClosedLoop, KeepingTheBdfHistoryAcrossSamplesAgreesWithRestarts) {
  for (auto mode : {CurrentMode::kIdeal, CurrentMode::kPiLoop}) {
    SimulationSetup s;
    s.controller.kind = ControllerKind::kImproved;
    s.current_loop.mode = mode;
    s.target_speed = 48.0;
    s.initial_speed = 20.0;
    s.duration_s = 1.0;
    const auto with = simulate(s);
    s.solver.reinit_each_sample = false;
    const auto without = simulate(s);
    EXPECT_NEAR(with.series.speed.back(), without.series.speed.back(), 1e-3);
    EXPECT_LT(without.stats.reinits, with.stats.reinits);
  }
}

}  // namespace
