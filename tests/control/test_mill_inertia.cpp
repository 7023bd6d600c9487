// The mill's inertia against closed forms (thin shell m R², disc m R²/2, parallel axis,
// the n² referral), the charge from a DEM fill, and the motor sizing rule's identities.
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/control/mill_inertia.hpp"
#include "sagmill/control/motor_sizing.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/sweep_config.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::control;
using sagmill::test::error_of;

const InertiaPart& part(const MillInertia& in, const std::string& name) {
  for (const auto& p : in.parts)
    if (p.name == name) return p;
  throw std::runtime_error("no part " + name);
}

sagmill::dem::DrumParameters paper_drum() {
  sagmill::dem::DrumParameters d;  // Φ6 × 4 m, 24 lifters of 150 × 150 mm, 20° faces
  return d;
}

TEST(MillInertia, AThinShellIsMRSquared) {
  const double R = 3.0, t = 1e-4;
  EXPECT_NEAR(annulus_inertia(10.0, R, R + t), ring_inertia(10.0, R + 0.5 * t), 1e-8 * 90.0);
  // The shell part of a mill whose shell is 1 mm thick: m R² at its mean radius.
  MillConstruction c;
  c.shell_thickness_m = 1e-3;
  const auto in = mill_inertia(paper_drum(), c, nullptr, Gear{30.0, 1.0}, 0.0);
  const auto& shell = part(in, "shell");
  const double r_mean = 3.0 + c.liner_thickness_m + 0.5e-3;
  EXPECT_NEAR(shell.mill_kg_m2, ring_inertia(shell.mass_kg, r_mean), 1e-6 * shell.mill_kg_m2);
  EXPECT_NEAR(shell.mass_kg, c.shell_density_kg_m3 * 2.0 * M_PI * r_mean * 1e-3 * 4.0,
              1e-9 * shell.mass_kg);
}

TEST(MillInertia, ASolidEndWallIsADiscOfHalfMRSquared) {
  EXPECT_DOUBLE_EQ(annulus_inertia(8.0, 0.0, 2.0), 0.5 * 8.0 * 4.0);
  MillConstruction c;
  c.end_wall_opening_radius_m = 0.0;
  const auto in = mill_inertia(paper_drum(), c, nullptr, Gear{30.0, 1.0}, 0.0);
  const auto& ends = part(in, "end walls");
  const double r = 3.0 + c.liner_thickness_m + c.shell_thickness_m;
  const double m_one = c.end_wall_density_kg_m3 * M_PI * r * r * c.end_wall_thickness_m;
  EXPECT_EQ(ends.count, 2u);
  EXPECT_NEAR(ends.mass_kg, 2.0 * m_one, 1e-9 * m_one);
  EXPECT_NEAR(ends.mill_kg_m2, 2.0 * 0.5 * m_one * r * r, 1e-9 * ends.mill_kg_m2);
}

TEST(MillInertia, APolygonsPolarMomentObeysTheParallelAxisTheorem) {
  // A w × h rectangle centred at (d, 0): J_c = A (w² + h²)/12, J_o = J_c + A d².
  const double w = 0.3, h = 0.2, d = 2.5;
  const auto s = polygon_section(
      {{d - w / 2, -h / 2}, {d + w / 2, -h / 2}, {d + w / 2, h / 2}, {d - w / 2, h / 2}});
  const double A = w * h;
  EXPECT_NEAR(s.area_m2, A, 1e-15);
  EXPECT_NEAR(s.centroid_radius_m, d, 1e-12);
  EXPECT_NEAR(s.polar_centroid_m4, A * (w * w + h * h) / 12.0, 1e-14);
  EXPECT_NEAR(s.polar_origin_m4, parallel_axis(A * (w * w + h * h) / 12.0, A, d), 1e-13);
  // Clockwise gives the same moments.
  const auto cw = polygon_section(
      {{d - w / 2, h / 2}, {d + w / 2, h / 2}, {d + w / 2, -h / 2}, {d - w / 2, -h / 2}});
  EXPECT_NEAR(cw.polar_origin_m4, s.polar_origin_m4, 1e-13);
}

TEST(MillInertia, LiftersAreBarsAtTheirCentroidRadiusWithTheParallelAxisTerm) {
  const auto drum = paper_drum();
  const auto s = lifter_section(drum);
  // The same cross-section as the DEM's drum generator.
  EXPECT_NEAR(s.area_m2, sagmill::dem::lifter_shape(drum).area_m2, 1e-12);
  EXPECT_GT(s.centroid_radius_m, 3.0 - drum.lifters.height_m);
  EXPECT_LT(s.centroid_radius_m, 3.0);
  EXPECT_NEAR(s.polar_origin_m4, parallel_axis(s.polar_centroid_m4, s.area_m2, s.centroid_radius_m),
              1e-14);
  MillConstruction c;
  const auto in = mill_inertia(drum, c, nullptr, Gear{30.0, 1.0}, 0.0);
  const auto& lifters = part(in, "lifters");
  const double m_one = c.lifter_density_kg_m3 * s.area_m2 * drum.length_m;
  EXPECT_EQ(lifters.count, 24u);
  EXPECT_NEAR(lifters.mill_kg_m2,
              24.0 * parallel_axis(c.lifter_density_kg_m3 * drum.length_m * s.polar_centroid_m4,
                                   m_one, s.centroid_radius_m),
              1e-9 * lifters.mill_kg_m2);
  // A parallel bar (0° faces) on a huge drum is nearly a rectangle: J_c → A (w² + h²)/12.
  sagmill::dem::DrumParameters big = drum;
  big.diameter_m = 200.0;
  big.lifters.face_angle_deg = 0.0;
  const auto r = lifter_section(big);
  const double A = 0.15 * 0.15;
  EXPECT_NEAR(r.area_m2, A, 1e-3 * A);
  EXPECT_NEAR(r.polar_centroid_m4, A * (0.15 * 0.15 + 0.15 * 0.15) / 12.0, 1e-2 * A * 0.00375);
}

TEST(MillInertia, EveryPartIsReferredToTheMotorThroughNSquared) {
  ChargeInertia charge;
  charge.mass_kg = 6000.0;
  charge.inertia_kg_m2 = 46000.0;
  charge.particles = 1250;
  const Gear gear{30.0, 0.98};  // the efficiency does not enter the inertia
  const auto in = mill_inertia(paper_drum(), MillConstruction{}, &charge, gear, 8.0);
  double sum = 0.0;
  for (const auto& p : in.parts) {
    EXPECT_DOUBLE_EQ(p.motor_kg_m2, p.mill_kg_m2 / 900.0) << p.name;
    sum += p.mill_kg_m2;
  }
  EXPECT_EQ(in.parts.size(), 5u);  // shell, liner, lifters, end walls, charge
  EXPECT_DOUBLE_EQ(in.mill_kg_m2, sum);
  EXPECT_DOUBLE_EQ(in.motor_kg_m2, 8.0 + sum / 900.0);
  EXPECT_DOUBLE_EQ(part(in, "charge").mill_kg_m2, 46000.0);
}

TEST(MillInertia, BadConstructionIsRefused) {
  MillConstruction c;
  c.shell_thickness_m = 0.0;
  EXPECT_NE(error_of([&] {
              mill_inertia(paper_drum(), c, nullptr, Gear{30, 1}, 0.0);
            }).find("mill.shell_thickness_m"),
            std::string::npos);
  MillConstruction o;
  o.end_wall_opening_radius_m = 4.0;
  EXPECT_NE(error_of([&] {
              mill_inertia(paper_drum(), o, nullptr, Gear{30, 1}, 0.0);
            }).find("end_wall_opening_radius_m"),
            std::string::npos);
}

TEST(MillInertia, TheChargeOfTheShippedSweepsFillIsARigidBodyInsideTheDrum) {
  const auto cfg =
      sagmill::sweep::read_sweep_config(sagmill::io::find_data_file("sweeps/drive-load.toml"));
  const auto c = charge_inertia_from_fill(cfg, 75.0, 10000.0);
  // 1,250 spheres of 75 mm and 2,678 kg/m³ in the 0.5 m slice × 8: the full drum's 10,000.
  EXPECT_EQ(c.particles, 1250u);
  EXPECT_EQ(c.full_drum_factor, 8.0);
  const double m = 10000.0 * M_PI / 6.0 * std::pow(0.075, 3) * 2678.0;
  EXPECT_NEAR(c.mass_kg, m, 1e-9 * m);
  // Settled in the lower part of the drum: m r_cm² < I < m R², the bed's r_g inside.
  EXPECT_GT(c.inertia_kg_m2, c.mass_kg * c.centre_of_mass_radius_m * c.centre_of_mass_radius_m);
  EXPECT_LT(c.radius_of_gyration_m, 3.0);
  EXPECT_GT(c.centre_of_mass_radius_m, 1.5);
  EXPECT_NE(error_of([&] { charge_inertia_from_fill(cfg, 90.0, 7500.0); }).find("(75, 10000)"),
            std::string::npos);
}

TEST(MotorSizing, TheRulesIdentitiesHold) {
  const SizingRule rule;
  const double t_load = 2371.5, w_op = 41.25, v = 563.4;
  const auto s = size_motor(rule, t_load, 0.0, w_op, v);
  const auto& m = s.motor;
  EXPECT_FALSE(s.start_governs);
  EXPECT_DOUBLE_EQ(s.rated_torque_n_m, 1.25 * t_load);
  EXPECT_DOUBLE_EQ(s.rated_power_w, s.rated_torque_n_m * w_op);
  EXPECT_EQ(m.pole_pairs, static_cast<int>(std::lround(2.0 * M_PI * 50.0 / w_op)));
  // T = 1.5 p psi i_q at the rated and at the limit current.
  EXPECT_NEAR(1.5 * m.pole_pairs * m.flux_wb * s.rated_current_a, s.rated_torque_n_m, 1e-9);
  EXPECT_NEAR(m.torque_constant() * m.current_limit_a, 1.5 * s.rated_torque_n_m, 1e-9);
  EXPECT_DOUBLE_EQ(m.max_speed_rad_s, 1.1 * w_op);
  // At the top speed and the current limit: back-EMF + R i and w L i fill (1 − h) V.
  const double we = m.pole_pairs * m.max_speed_rad_s, i = m.current_limit_a;
  const double vq = m.resistance_ohm * i + we * m.flux_wb, vd = we * m.inductance_h * i;
  EXPECT_NEAR(std::hypot(vq, vd), 0.95 * v, 1e-9 * v);
  EXPECT_NEAR(we * m.inductance_h * i, 0.3 * v, 1e-9 * v);  // x = 0.3 pu
  EXPECT_NEAR(m.resistance_ohm * i, 0.01 * v, 1e-9 * v);    // r = 0.01 pu
  // The rotor carries T_r at the air-gap shear stress: T = 2 sigma pi r² l.
  EXPECT_NEAR(2.0 * 30000.0 * M_PI * s.rotor_radius_m * s.rotor_radius_m * s.rotor_length_m,
              s.rated_torque_n_m, 1e-9 * s.rated_torque_n_m);
  // It holds the load at w_op; the paper's motor (24 N m) does not.
  EXPECT_NO_THROW(check_reachable(m, w_op, t_load));
  EXPECT_THROW(check_reachable(MotorParams{}, w_op, t_load), sagmill::InputError);
}

TEST(MotorSizing, TheStartFromRestGovernsWhenTheOverloadCannotCoverIt) {
  const SizingRule rule;
  const auto s = size_motor(rule, 1000.0, 3000.0, 40.0, 563.4);
  EXPECT_TRUE(s.start_governs);
  EXPECT_DOUBLE_EQ(s.rated_torque_n_m, 1.25 * 3000.0 / 1.5);
  EXPECT_DOUBLE_EQ(s.max_torque_n_m, 1.25 * 3000.0);  // T_max = margin × T_start
  EXPECT_NO_THROW(check_reachable(s.motor, 40.0, 3000.0, 20.0));
  EXPECT_NE(error_of([&] { size_motor(rule, 0.0, 0.0, 40.0, 563.4); }).find("load"),
            std::string::npos);
  SizingRule bad;
  bad.reactance_pu = 0.96;  // leaves no voltage for the back-EMF with 5 % headroom
  EXPECT_NE(error_of([&] { size_motor(bad, 1.0, 0.0, 40.0, 563.4); }).find("back-EMF"),
            std::string::npos);
}

}  // namespace
