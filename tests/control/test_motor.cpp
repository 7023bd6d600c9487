// Motor model: the paper's M, the torque equation, the analytic Jacobian.
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/control/load_torque.hpp"
#include "sagmill/control/motor.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::control;

TEST(Motor, PaperPresetReproducesItsModelGain) {
  MotorParams m;  // defaults are the paper's Eq. (32): P = 4, phi = 0.2 Wb, J = 0.01
  const double P = 4, phi = 0.2, J = 0.01;
  EXPECT_DOUBLE_EQ(m.model_gain(), 3.0 * P * P * phi / (2.0 * J));  // Eq. (22): 480
  EXPECT_DOUBLE_EQ(m.torque_constant(), 1.5 * P * phi);             // Eq. (18)
  m.frame = SpeedFrame::kMechanical;
  EXPECT_DOUBLE_EQ(m.model_gain(), 1.5 * P * phi / J);
}

TEST(Motor, MechanicalEquation) {
  MotorParams m;
  m.viscous_friction_n_m_s = 0.01;
  const auto load = LoadTorque::constant(0.3);
  PlantInput in;
  in.iq = 2.0;
  const double y[1] = {10.0};
  double f[1];
  plant_derivative(m, in, &load, 0.0, y, f);
  EXPECT_NEAR(f[0], (1.5 * 4 * 0.2 * 2.0 - 0.3 - 0.01 * 10.0) / 0.01, 1e-12);
}

TEST(Motor, AnalyticJacobianMatchesFiniteDifferences) {
  MotorParams m;
  m.viscous_friction_n_m_s = 0.02;
  const auto load = LoadTorque::table(LoadKind::kTableSpeed, {0.0, 50.0}, {0.0, 1.0}, "t");
  PlantInput in;
  in.mode = CurrentMode::kPiLoop;
  in.vd = 3.0;
  in.vq = 20.0;
  const double y[3] = {0.7, 2.5, 12.0};
  double jac[9];
  plant_jacobian(m, in, &load, 0.1, y, jac);
  for (int j = 0; j < 3; ++j) {
    double yp[3] = {y[0], y[1], y[2]}, ym[3] = {y[0], y[1], y[2]};
    const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
    yp[j] += h;
    ym[j] -= h;
    double fp[3], fm[3];
    plant_derivative(m, in, &load, 0.1, yp, fp);
    plant_derivative(m, in, &load, 0.1, ym, fm);
    for (int i = 0; i < 3; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      EXPECT_NEAR(jac[i * 3 + j], fd, 1e-5 * std::max(1.0, std::abs(fd))) << i << "," << j;
    }
  }
}

TEST(Motor, NonPositiveParametersAreInputErrors) {
  MotorParams m;
  m.inertia_kg_m2 = 0.0;
  EXPECT_THROW(m.validate(), sagmill::InputError);
  m = MotorParams{};
  m.pole_pairs = 0;
  EXPECT_THROW(m.validate(), sagmill::InputError);
  m = MotorParams{};
  m.inductance_h = -1e-3;
  EXPECT_THROW(m.validate(), sagmill::InputError);
}

}  // namespace
