// Validation of the turning mill against physics:
//  * above critical speed with lifters and high friction the charge centrifuges: every
//    particle at the shell, co-rotating with the drum;
//  * in steady rotation the drive torque balances the torque of gravity on the charge about
//    the axis (dL/dt = 0 on average): <T_z> = M g <x_cm>, so P = ω M g <x_cm> — the
//    torque-arm model of mill power, here an exact time-averaged balance;
//  * the same lifter-less drum as a mesh and as the analytic cylinder gives the same power
//    and charge profile within statistical error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mill_test_util.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/measure/batch_means.hpp"

namespace sagmill::dem {
namespace {

struct Averages {
  MeanWithError power, torque, x_cm, y_cm, gravity_torque;
};

Averages run_and_average(Mill& m, double transient_s, double sample_s, double every_s) {
  m.rotate(transient_s, transient_s);
  std::vector<double> p, t, x, y, g;
  const double mass = m.fill_report().charge_mass_kg;
  const double steps = std::round(sample_s / every_s);
  for (int k = 0; k < steps; ++k) {
    m.rotate(every_s, every_s);
    p.push_back(m.drum_power_w());
    t.push_back(m.drum_torque_z_n_m());
    const ChargeState c = m.charge_state();
    x.push_back(c.centre_of_mass.x);
    y.push_back(c.centre_of_mass.y);
    g.push_back(mass * sagmill::analytic::kStandardGravity * c.centre_of_mass.x);
  }
  return {batch_means(p), batch_means(t), batch_means(x), batch_means(y), batch_means(g)};
}

TEST(ValidateDrumMill, AboveCriticalSpeedWithLiftersTheChargeCentrifuges) {
  MillSpec s = test::small_mill(150, 1.0);
  const double wc = test::critical_speed(0.5);
  const double w = 2.0 * wc;
  s.speed = OmegaSchedule::ramp(0.0, w, 0.0, 1.0);
  Mill m(s);
  m.fill();
  m.rotate(3.0, 0.5);  // 1 s ramp, 2 s at full speed
  const ParticleData& p = m.simulation().particles();
  double rho_min = 1.0, slip_sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i], p.y[i]);
    rho_min = std::min(rho_min, rho);
    const Vec3 drum_v{-w * p.y[i], w * p.x[i], 0.0};
    slip_sum += norm(p.velocity(i) - drum_v);
  }
  const double slip = slip_sum / p.size() / (w * 0.5);
  const ChargeState c = m.charge_state();
  std::printf(
      "centrifuging at %.2f rad/s (2 × critical): innermost centre at %.3f m of R = 0.5, "
      "mean speed relative to the drum %.2g of ω R, %.0f %% at the shell\n",
      w, rho_min, slip, 100.0 * c.fraction_at_shell);
  EXPECT_GT(rho_min, 0.5 - 0.05 - 0.04);  // within a lifter height + one diameter of R
  EXPECT_EQ(c.fraction_at_shell, 1.0);
  EXPECT_LT(slip, 0.1);  // turning with the drum (falling or cascading would be ~1)
  // (Less than a monolayer: the charge stays where it was pinned, a clump turning with the
  // drum, so its centre of mass is off the axis and moves round with it.)
}

TEST(ValidateDrumMill, DriveTorqueBalancesTheGravityTorqueOfTheCharge) {
  MillSpec s = test::small_mill(300, 0.5);
  const double w = 0.7 * test::critical_speed(0.5);
  s.speed = OmegaSchedule::ramp(0.0, w, 0.0, 0.3);
  Mill m(s);
  m.fill();
  const Averages a = run_and_average(m, 0.7, 2.0, 0.01);
  const double err = std::hypot(a.torque.standard_error, a.gravity_torque.standard_error);
  std::printf("torque %.2f ± %.2f N m, M g x_cm %.2f ± %.2f N m, power %.1f W at %.2f rad/s\n",
              a.torque.mean, a.torque.standard_error, a.gravity_torque.mean,
              a.gravity_torque.standard_error, a.power.mean, w);
  EXPECT_GT(a.torque.mean, 0.0);
  EXPECT_GT(a.power.mean, 0.0);
  EXPECT_NEAR(a.torque.mean, a.gravity_torque.mean, 4.0 * err + 0.05 * a.torque.mean);
  EXPECT_NEAR(a.power.mean, w * a.torque.mean, 1e-9 * a.power.mean);
}

MillSpec lifterless(const std::string& wall) {
  MillSpec s = test::small_mill(200, 0.8);
  s.wall_type = wall;
  s.drum.lifters.count = 0;
  s.speed = OmegaSchedule::ramp(0.0, 3.0, 0.0, 0.3);
  return s;
}

TEST(ValidateDrumMill, MeshAndAnalyticCylinderAgree) {
  // The same closed lifter-less drum: mesh (96-gon shell, end walls) and analytic cylinder
  // with turning end plates.
  Mill mesh(lifterless("mesh")), cyl(lifterless("cylinder"));
  mesh.fill();
  cyl.fill();
  const Averages a = run_and_average(mesh, 1.0, 3.0, 0.01);
  const Averages b = run_and_average(cyl, 1.0, 3.0, 0.01);
  auto check = [](const char* what, const MeanWithError& x, const MeanWithError& y, double floor) {
    const double e = std::hypot(x.standard_error, y.standard_error);
    std::printf("%s: mesh %.4g ± %.2g, cylinder %.4g ± %.2g\n", what, x.mean, x.standard_error,
                y.mean, y.standard_error);
    EXPECT_NEAR(x.mean, y.mean, 4.0 * e + floor) << what;
  };
  check("power (W)", a.power, b.power, 0.03 * std::abs(b.power.mean));
  check("x_cm (m)", a.x_cm, b.x_cm, 0.005);
  check("y_cm (m)", a.y_cm, b.y_cm, 0.005);
  EXPECT_GT(b.power.mean, 0.0);
  EXPECT_GT(b.x_cm.mean, 0.01);  // the charge is dragged up on the rising (+x) side
}

}  // namespace
}  // namespace sagmill::dem
