// Slow study (label `slow`, kept out of CI): the full default drum — Φ6 × 4 m, 24 lifters,
// 10,000 × 75 mm ore (paper-table1.toml materials), packing fill — turning at 1.5 rad/s.
//  * the drive power is positive and of the order of the torque-arm estimate
//    P ≈ ω M g r_cm sin θ_cm (r_cm ≈ 2.8 m, θ_cm ≈ 35° → ≈ 140 kW for M = 5.9 t), and
//    balances the charge's gravity torque exactly on average: <T_z> = M g <x_cm>;
//  * the mesh wall's cache stays fresh: stale BVH fallbacks are a small fraction of queries;
//  * the regime is reported: the fraction of the charge packed at the shell above the axis
//    (riding over the top between lifters).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/batch_means.hpp"
#include "sagmill/io/data_path.hpp"

namespace sagmill::dem {
namespace {

TEST(SlowDrum, DefaultChargeAtOnePointFiveRadPerSecond) {
  MillSpec s;
  s.materials = load_materials(io::find_data_file("materials/paper-table1.toml"));
  s.simulation.model.rolling = "cdt";
  s.speed = OmegaSchedule::ramp(0.0, 1.5, 0.0, 0.5);
  Mill m(s);
  m.fill();
  const FillReport f = m.fill_report();
  std::printf(
      "fill: %zu ore, solid %.2f %%, bulk %.2f %% of %.2f m³, %.0f kg, settled %d in "
      "%.2f s\n",
      f.inserted, 100.0 * f.solid_fraction, 100.0 * f.bulk_fraction, f.drum_volume_m3,
      f.charge_mass_kg, f.settled, f.settle_time_s);
  m.rotate(4.0, 0.5);  // to steady state (≈ 1 revolution)
  std::vector<double> p, gt, t, over;
  for (int k = 0; k < 300; ++k) {  // 3 s
    m.rotate(0.01, 0.01);
    p.push_back(m.drum_power_w());
    t.push_back(m.drum_torque_z_n_m());
    const ChargeState c = m.charge_state();
    gt.push_back(f.charge_mass_kg * sagmill::analytic::kStandardGravity * c.centre_of_mass.x);
    over.push_back(c.fraction_riding_over_top);
  }
  const MeanWithError P = batch_means(p), T = batch_means(t), G = batch_means(gt),
                      O = batch_means(over);
  const ChargeState c = m.charge_state();
  const double r_cm = std::hypot(c.centre_of_mass.x, c.centre_of_mass.y);
  const double theta_cm = std::atan2(c.centre_of_mass.x, -c.centre_of_mass.y);
  std::printf(
      "power %.1f ± %.1f kW; torque %.1f ± %.1f kN m; M g x_cm %.1f ± %.1f kN m; "
      "r_cm %.2f m, θ_cm %.1f°; riding over the top %.1f %%; stale %.3g %% of %zu "
      "queries, %zu early rebuilds\n",
      1e-3 * P.mean, 1e-3 * P.standard_error, 1e-3 * T.mean, 1e-3 * T.standard_error, 1e-3 * G.mean,
      1e-3 * G.standard_error, r_cm, theta_cm * 180.0 / M_PI, 100.0 * O.mean,
      100.0 * m.stale_queries() / std::max<double>(1, m.wall_queries()), m.wall_queries(),
      m.stale_rebuilds());
  // Order of magnitude of the torque-arm estimate ω M g r_cm sin θ_cm ≈ 140 kW.
  EXPECT_GT(P.mean, 30e3);
  EXPECT_LT(P.mean, 600e3);
  EXPECT_NEAR(T.mean, G.mean, 4.0 * std::hypot(T.standard_error, G.standard_error) + 0.05 * T.mean);
  EXPECT_LT(static_cast<double>(m.stale_queries()), 0.05 * m.wall_queries());
}

}  // namespace
}  // namespace sagmill::dem
