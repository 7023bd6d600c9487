// The DEM's load for the drive: the torque–speed interpolants against hand values, the gear
// (power through an ideal gear, the losses of a real one), the mill curve referred to the
// motor, and the reader of a sweep's nz_curves.csv / optimal_speeds.csv with its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sagmill/control/dem_load.hpp"
#include "sagmill/control/gear.hpp"
#include "sagmill/control/load_torque.hpp"
#include "sagmill/control/torque_speed_curve.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::control;
using sagmill::test::error_of;

TorqueSpeedCurve curve(std::vector<double> x, std::vector<double> y, CurveInterpolation kind,
                       std::vector<double> e = {}) {
  if (e.empty()) e.assign(x.size(), 0.0);
  return TorqueSpeedCurve(std::move(x), std::move(y), std::move(e), kind, "test");
}

TEST(TorqueSpeedCurve, LinearInterpolationAgainstHandValues) {
  const auto c = curve({0.2, 0.8, 1.4}, {88.0, 112.0, 66.0}, CurveInterpolation::kLinear);
  EXPECT_DOUBLE_EQ(c.torque(0.5), 100.0);      // halfway 88 → 112
  EXPECT_DOUBLE_EQ(c.torque(1.1), 89.0);       // halfway 112 → 66
  EXPECT_DOUBLE_EQ(c.slope(0.5), 24.0 / 0.6);  // (112 − 88) / 0.6
  EXPECT_DOUBLE_EQ(c.slope(1.1), -46.0 / 0.6);
  EXPECT_DOUBLE_EQ(c.torque(0.8), 112.0);  // at a knot
  // Held outside the table, with no slope there.
  EXPECT_EQ(c.torque(0.0), 88.0);
  EXPECT_EQ(c.torque(3.0), 66.0);
  EXPECT_EQ(c.slope(0.0), 0.0);
  EXPECT_EQ(c.slope(3.0), 0.0);
}

TEST(TorqueSpeedCurve, PchipAgainstHandValues) {
  // (0, 0), (1, 1), (2, 4): Fritsch–Carlson slopes d = (0, 1.5, 4) — the interior one the
  // harmonic mean 2 / (1/1 + 1/3), the ends the three-point formula (3·1 − 3)/2 = 0 and
  // (3·3 − 1)/2 = 4. Hermite at t = ½: y = ½ y0 + ⅛ d0 + ½ y1 − ⅛ d1.
  const auto c = curve({0.0, 1.0, 2.0}, {0.0, 1.0, 4.0}, CurveInterpolation::kPchip);
  EXPECT_DOUBLE_EQ(c.knot_slopes()[0], 0.0);
  EXPECT_DOUBLE_EQ(c.knot_slopes()[1], 1.5);
  EXPECT_DOUBLE_EQ(c.knot_slopes()[2], 4.0);
  EXPECT_DOUBLE_EQ(c.torque(0.5), 0.5 - 0.125 * 1.5);              // 0.3125
  EXPECT_DOUBLE_EQ(c.torque(1.5), 0.5 + 0.125 * 1.5 + 2.0 - 0.5);  // 2.1875
  EXPECT_DOUBLE_EQ(c.torque(1.0), 1.0);
  EXPECT_NEAR(c.slope(1.0), 1.5, 1e-12);
  // dy/dx at t = ½ of [0, 1]: (h00' y0 + h10' d0 + h01' y1 + h11' d1) = 1.5 − 0.25 · 1.5.
  EXPECT_NEAR(c.slope(0.5), 1.5 - 0.25 * 1.5, 1e-12);
}

TEST(TorqueSpeedCurve, PchipHasNoOvershootAtAPeakAndIsC1) {
  // A peak at the knot 0.8 (the DEM curve's shape): slope 0 there, never above the peak.
  const auto c =
      curve({0.2, 0.4, 0.8, 1.2, 1.6}, {88.0, 99.0, 112.7, 95.0, 35.0}, CurveInterpolation::kPchip);
  EXPECT_EQ(c.knot_slopes()[2], 0.0);
  for (int i = 0; i <= 1400; ++i) {
    const double w = 0.2 + i * 1e-3;
    EXPECT_LE(c.torque(w), 112.7 + 1e-12) << w;
    if (w > 0.8 && w < 1.6) {
      EXPECT_LE(c.slope(w), 1e-12) << w;  // monotone where the data are
    }
  }
  // Continuous slope across a knot (the cubic pieces meet with the knot's slope).
  EXPECT_NEAR(c.slope(1.2 - 1e-9), c.slope(1.2 + 1e-9), 1e-4);
}

TEST(TorqueSpeedCurve, TheBandIsTheMeanPlusKLinearStandardErrors) {
  const auto c =
      curve({1.0, 2.0}, {10.0, 20.0}, CurveInterpolation::kPchip, std::vector<double>{1.0, 3.0});
  EXPECT_DOUBLE_EQ(c.torque_err(1.5), 2.0);
  EXPECT_DOUBLE_EQ(c.torque(1.5, 2.0), 15.0 + 2.0 * 2.0);
  EXPECT_DOUBLE_EQ(c.torque(1.5, -1.0), 13.0);
  EXPECT_DOUBLE_EQ(c.slope(1.5, 2.0), 10.0 + 2.0 * 2.0);
  EXPECT_DOUBLE_EQ(c.torque(0.0, 1.0), 11.0);  // held: mean and error of the first point
  double at = 0.0;
  EXPECT_DOUBLE_EQ(c.max_abs_torque(0.0, 1.5, 0.0, &at), 15.0);
  EXPECT_DOUBLE_EQ(at, 1.5);
}

TEST(TorqueSpeedCurve, BadPointsAreRefused) {
  EXPECT_NE(error_of([] {
              curve({1.0, 1.0}, {1.0, 2.0}, CurveInterpolation::kLinear);
            }).find("strictly increasing"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              curve({1.0, 2.0}, {1.0, 2.0}, CurveInterpolation::kLinear, {0.1, -0.1});
            }).find("negative"),
            std::string::npos);
  EXPECT_NE(error_of([] { curve({}, {}, CurveInterpolation::kLinear); }).find("at least one"),
            std::string::npos);
}

TEST(Gear, AnIdealGearConservesPower) {
  const Gear g{30.0, 1.0};
  for (double t_mill : {70e3, -5e3}) {
    for (double w_mill : {1.375, 0.2, -0.4}) {
      const double w_m = g.motor_speed(w_mill);
      const double t_m = g.motor_torque(t_mill, w_mill);
      EXPECT_NEAR(t_m * w_m, t_mill * w_mill, 1e-9 * std::abs(t_mill * w_mill));
      EXPECT_DOUBLE_EQ(g.mill_speed(w_m), w_mill);
    }
  }
  EXPECT_DOUBLE_EQ(g.motor_inertia(900.0), 1.0);  // J / n²
}

TEST(Gear, ARealGearLosesPowerWhicheverWayItFlows) {
  const Gear g{30.0, 0.98};
  const double w_mill = 1.375;
  // Driving: the motor gives the mill's power and the loss, P_m = P_mill / eta.
  const double t_drive = g.motor_torque(70e3, w_mill);
  EXPECT_DOUBLE_EQ(t_drive, 70e3 / (30.0 * 0.98));
  EXPECT_NEAR(t_drive * g.motor_speed(w_mill) * 0.98, 70e3 * w_mill, 1e-6);
  // Overhauling (the mill drives the motor): the motor receives P_mill eta.
  const double t_over = g.motor_torque(-70e3, w_mill);
  EXPECT_NEAR(t_over * g.motor_speed(w_mill), -70e3 * w_mill * 0.98, 1e-6);
  EXPECT_NE(error_of([] { Gear{30.0, 1.2}.validate("target"); }).find("(0, 1]"), std::string::npos);
  EXPECT_NE(error_of([] { Gear{0.0, 1.0}.validate("target"); }).find("target"), std::string::npos);
}

TEST(LoadTorque, AMillCurveIsReferredThroughTheGearWithItsSlope) {
  auto c = std::make_shared<const TorqueSpeedCurve>(
      std::vector<double>{0.2, 0.8, 1.4, 1.7}, std::vector<double>{88e3, 112e3, 66e3, 22e3},
      std::vector<double>{400.0, 800.0, 500.0, 1200.0}, CurveInterpolation::kPchip, "curve");
  const Gear g{30.0, 0.98};
  const auto load = LoadTorque::mill_curve(c, g, 1.0);
  EXPECT_EQ(load.kind(), LoadKind::kMillCurve);
  const double w_m = 30.0 * 1.1;
  EXPECT_DOUBLE_EQ(load.torque(0.0, w_m), c->torque(1.1, 1.0) / (30.0 * 0.98));
  // The Jacobian's slope against a central difference.
  const double h = 1e-4;
  const double fd = (load.torque(0.0, w_m + h) - load.torque(0.0, w_m - h)) / (2.0 * h);
  EXPECT_NEAR(load.d_torque_d_speed(0.0, w_m), fd, 1e-6 * std::abs(fd));
  // The largest load from rest to 1.4 rad/s at the mill is the knot at 0.8 rad/s.
  double at = 0.0;
  EXPECT_DOUBLE_EQ(load.peak_torque(0.0, 30.0 * 1.4, &at), (112e3 + 800.0) / (30.0 * 0.98));
  EXPECT_NEAR(at, 30.0 * 0.8, 1e-9);
  // A step of the charge: × 1.1 from 5 s on, a breakpoint and the disturbance instant.
  const auto stepped = LoadTorque::mill_curve(c, g, 0.0, 1.1, 5.0);
  EXPECT_DOUBLE_EQ(stepped.torque(4.9, w_m), c->torque(1.1) / (30.0 * 0.98));
  EXPECT_DOUBLE_EQ(stepped.torque(5.0, w_m), 1.1 * c->torque(1.1) / (30.0 * 0.98));
  EXPECT_EQ(stepped.breakpoints(), std::vector<double>{5.0});
  EXPECT_EQ(stepped.disturbance_time(), 5.0);
  EXPECT_LT(load.disturbance_time(), 0.0);
}

// A table as sag_sweep writes it: provenance line, the columns the reader needs.
std::string table(const std::string& rows) {
  return "# generated by sag_sweep sagmill 0.1.0 (abc123) config_hash=fnv1a64:00000000000000aa\n"
         "index,size_mm,number,status,omega_rad_s,torque_kn_m,torque_kn_m_err,steady,average_s,"
         "full_drum_factor,torque_full_kn_m,torque_full_kn_m_err\n" +
         rows;
}

const char* kRows =
    "0,75,10000,ok,0.4,12.5,0.06,0,8,8,100,0.5\n"
    "0,75,10000,ok,0.8,14,0.1,0,8,8,112,0.8\n"
    "0,75,10000,ok,1.2,12,0.16,1,8,8,96,1.3\n"
    "0,75,10000,ok,1.6,4.5,0.14,0,8,8,36,1.1\n"
    "1,100,5000,failed,1.2,,,0,0,8,,\n"
    "2,50,5000,edge,0.8,1,0.1,0,8,8,8,0.8\n"
    "2,50,5000,edge,1.2,1,0.1,0,0,8,8,0.8\n";

TEST(DemLoad, ReadsTheFullDrumTorqueOfTheCaseInNewtonMetres) {
  sagmill::test::TempDir dir;
  sagmill::io::write_file_atomically(dir / "nz_curves.csv", table(kRows));
  const auto d = read_dem_torque_curve(dir / "nz_curves.csv", 75.0, 10000.0);
  EXPECT_EQ(d.points, 4u);
  EXPECT_EQ(d.steady_points, 1u);
  EXPECT_EQ(d.full_drum_factor, 8.0);
  EXPECT_EQ(d.provenance.tool, "sag_sweep");
  EXPECT_EQ(d.provenance.version, "0.1.0");
  EXPECT_EQ(d.provenance.revision, "abc123");
  EXPECT_EQ(d.provenance.config_hash, "fnv1a64:00000000000000aa");
  EXPECT_DOUBLE_EQ(d.curve->torque(0.8), 112e3);  // torque_full_kn_m, not the slice's
  EXPECT_DOUBLE_EQ(d.curve->torque_err(1.2), 1300.0);
  EXPECT_EQ(d.curve->min_speed(), 0.4);
  EXPECT_EQ(d.curve->max_speed(), 1.6);
}

TEST(DemLoad, RefusesACaseNotInTheTableNamingTheCasesThatAre) {
  sagmill::test::TempDir dir;
  sagmill::io::write_file_atomically(dir / "nz_curves.csv", table(kRows));
  const std::string missing =
      error_of([&] { read_dem_torque_curve(dir / "nz_curves.csv", 90.0, 7500.0); });
  for (const char* s : {"(90, 7500)", "(75, 10000): 4 rows, status ok", "(100, 5000)",
                        "(50, 5000): 2 rows, status edge", "nz_curves.csv"})
    EXPECT_NE(missing.find(s), std::string::npos) << s << " not in: " << missing;
  EXPECT_NE(
      error_of([&] { read_dem_torque_curve(dir / "nz_curves.csv", 100.0, 5000.0); }).find("failed"),
      std::string::npos);
  // Two rows, one of them not averaged: 1 usable point, fewer than 3.
  const std::string few =
      error_of([&] { read_dem_torque_curve(dir / "nz_curves.csv", 50.0, 5000.0); });
  EXPECT_NE(few.find("1 usable points"), std::string::npos) << few;
  EXPECT_NE(few.find("min_points = 3"), std::string::npos) << few;
}

TEST(DemLoad, RefusesATableWithoutProvenanceOrFullDrumColumns) {
  sagmill::test::TempDir dir;
  sagmill::io::write_file_atomically(dir / "a.csv",
                                     "size_mm,number,status,omega_rad_s\n75,10000,ok,1\n");
  EXPECT_NE(
      error_of([&] { read_dem_torque_curve(dir / "a.csv", 75.0, 10000.0); }).find("provenance"),
      std::string::npos);
  sagmill::io::write_file_atomically(
      dir / "b.csv",
      "# generated by sag_sweep sagmill 0.1.0 (abc) config_hash=fnv1a64:1\n"
      "index,size_mm,number,status,omega_rad_s,torque_kn_m,torque_kn_m_err,average_s\n"
      "0,75,10000,ok,1,1,0.1,8\n");
  EXPECT_NE(error_of([&] {
              read_dem_torque_curve(dir / "b.csv", 75.0, 10000.0);
            }).find("torque_full_kn_m"),
            std::string::npos);
  sagmill::io::write_file_atomically(
      dir / "c.csv",
      "# generated by sag_control sagmill 0.1.0 (abc) config_hash=fnv1a64:1\nx\n1\n");
  EXPECT_NE(error_of([&] {
              read_dem_torque_curve(dir / "c.csv", 75.0, 10000.0);
            }).find("not by sag_sweep"),
            std::string::npos);
}

TEST(DemLoad, TheShippedTableIsTheFullDrumsAndPowerIsTorqueTimesSpeed) {
  const auto file = sagmill::io::find_data_file("loads/drive-load/nz_curves.csv");
  const auto d = read_dem_torque_curve(file, 75.0, 10000.0);
  EXPECT_GE(d.points, 10u);
  EXPECT_EQ(d.full_drum_factor, 8.0);  // the 0.5 m slice of the 4 m drum
  // The reader's units against the table's own power column: P = T w, kW = kN m × rad/s.
  const auto t = sagmill::io::read_csv(file);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double w = t.number(r, t.column("omega_rad_s"));
    const double p_w = 1e3 * t.number(r, t.column("power_full_kw"));
    EXPECT_NEAR(d.curve->torque(w) * w, p_w, 1e-9 * p_w) << w;
  }
  const auto o = read_dem_optimum(
      sagmill::io::find_data_file("loads/drive-load/optimal_speeds.csv"), 75.0, 10000.0);
  EXPECT_TRUE(d.curve->inside(o.omega_rad_s));
  EXPECT_EQ(o.provenance.config_hash, d.provenance.config_hash);  // the same sweep
}

TEST(DemLoad, AnOptimumNeedsAnOkCase) {
  sagmill::test::TempDir dir;
  sagmill::io::write_file_atomically(
      dir / "o.csv",
      "# generated by sag_sweep sagmill 0.1.0 (abc) config_hash=fnv1a64:1\n"
      "index,size_mm,number,status,optimal_speed_rad_s,optimal_speed_err_rad_s,torque_full_kn_m,"
      "power_full_kw,reason\n"
      "0,75,10000,ok,1.38,0.02,70,96,\n"
      "1,50,5000,edge,,,,,largest NZ at 1.40\n");
  const auto o = read_dem_optimum(dir / "o.csv", 75.0, 10000.0);
  EXPECT_DOUBLE_EQ(o.omega_rad_s, 1.38);
  EXPECT_DOUBLE_EQ(o.torque_full_n_m, 70e3);
  const std::string edge = error_of([&] { read_dem_optimum(dir / "o.csv", 50.0, 5000.0); });
  EXPECT_NE(edge.find("edge"), std::string::npos) << edge;
  EXPECT_NE(edge.find("largest NZ at 1.40"), std::string::npos) << edge;
  EXPECT_NE(error_of([&] { read_dem_optimum(dir / "o.csv", 60.0, 5000.0); }).find("no case"),
            std::string::npos);
}

}  // namespace
