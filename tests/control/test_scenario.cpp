// Scenario files: the target speed of Eq. (20) and the rejection of bad input.
#include <gtest/gtest.h>

#include <string>

#include "sagmill/control/scenario.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::control;

// The paper's Eq. (13), written out independently of the model file.
double eq13(double number, double size) {
  return 1.52698 + 8.785e-6 * number + 3.25734e-4 * size + 2.2246e-8 * number * size -
         3.79146e-10 * number * number + 1.69618e-7 * size * size;
}

std::string message_of(const std::string& toml) {
  sagmill::test::TempDir dir;
  const auto path = dir / "s.toml";
  sagmill::io::write_file_atomically(path, toml);
  try {
    load_scenario(path);
  } catch (const sagmill::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, PaperTargetsComeFromTheModelNotFromThePaperText) {
  struct Case {
    const char* file;
    double number, size, paper;
  } cases[] = {{"scenarios/paper-low-speed.toml", 7000, 65, 47.46},
               {"scenarios/paper-high-speed.toml", 9000, 60, 48.22},
               {"scenarios/paper-start.toml", 7500, 90, 49.1}};
  for (const auto& c : cases) {
    const auto sc = load_scenario(sagmill::io::find_data_file(c.file));
    EXPECT_NEAR(sc.target.target_speed_rad_s, 30.0 * eq13(c.number, c.size), 1e-9) << c.file;
    ASSERT_TRUE(sc.target.paper_target_rad_s.has_value());
    EXPECT_EQ(*sc.target.paper_target_rad_s, c.paper);
    EXPECT_DOUBLE_EQ(sc.setup.motor.model_gain(), 3.0 * 4 * 4 * 0.2 / (2 * 0.01));  // Eq. (22)
    EXPECT_EQ(sc.controllers.size(), 2u);
  }
  // The paper's text differs from its own Eq. (13) at (7000, 65) and (7500, 90).
  EXPECT_NEAR(eq13(7000, 65), 1.6019, 5e-5);
  EXPECT_NEAR(eq13(7500, 90), 1.6172, 5e-5);
}

TEST(Scenario, StartAtTargetAndDisturbance) {
  const auto sc = load_scenario(sagmill::io::find_data_file("scenarios/paper-disturbance.toml"));
  EXPECT_EQ(sc.setup.initial_speed, sc.setup.target_speed);
  EXPECT_EQ(sc.metrics.disturbance_time_s, 1.0);
  EXPECT_EQ(sc.setup.load.kind(), LoadKind::kStep);
}

TEST(Scenario, MillSideTorqueTableIsReferredThroughTheGear) {
  sagmill::test::TempDir dir;
  sagmill::io::write_file_atomically(dir / "mill.csv",
                                     "speed_rad_s,torque_n_m\n0.0,6.0\n0.8,8.0\n1.4,11.0\n");
  sagmill::io::write_file_atomically(
      dir / "s.toml",
      "[target]\nspeed_rad_s = 40.0\ngear_ratio = 30.0\ngear_efficiency = 0.98\n"
      "[motor]\nspeed_frame = \"mechanical\"\n"
      "[load]\ntype = \"table\"\nfile = \"mill.csv\"\nagainst = \"speed\"\nat = \"mill\"\n");
  const auto sc = load_scenario(dir / "s.toml");
  EXPECT_EQ(sc.setup.load.kind(), LoadKind::kTableSpeed);
  // Mill speed 1.1 rad/s lies halfway between the rows (0.8, 8.0) and (1.4, 11.0); the
  // motor drives the mill through the gear: T_m = T_mill / (n eta).
  EXPECT_NEAR(sc.setup.load.torque(0.0, 30.0 * 1.1), 9.5 / (30.0 * 0.98), 1e-12);
  EXPECT_NEAR(sc.setup.load.d_torque_d_speed(0.0, 30.0 * 1.1), 3.0 / 0.6 / (30.0 * 0.98) / 30.0,
              1e-12);
}

// A scenario on the shipped DEM load (absolute paths: it is written to a temporary folder).
std::string dem_scenario(const std::string& extra_target, const std::string& motor,
                         const std::string& extra_load = "") {
  const std::string loads = sagmill::test::data_path("loads/drive-load");
  return "[scenario]\nduration_s = 0.5\n"
         "[target]\noptimal_speeds = \"" +
         loads + "/optimal_speeds.csv\"\ngear_ratio = 30.0\n" + extra_target +
         "[motor]\nspeed_frame = \"mechanical\"\n" + motor + "[load]\ntype = \"dem\"\nfile = \"" +
         loads + "/nz_curves.csv\"\n" + extra_load;
}

TEST(DemScenario, ThePapersMotorIsRefusedOnTheDemLoadNamingTorqueNeededAndAvailable) {
  // The paper's motor: J = 0.01 kg m², 20 A of 1.2 N m/A.
  const std::string msg = message_of(dem_scenario("size_mm = 75.0\nnumber = 10000\n", ""));
  for (const char* s :
       {"outside the motor's reach", "the load needs T = ", "N m at the motor shaft",
        "on the way from the start", "T_max = 1.5 p psi i_max = 24 N m", "current_limit_a = 20 A",
        "[motor.sizing]"})
    EXPECT_NE(msg.find(s), std::string::npos) << s << " not in: " << msg;
}

TEST(DemScenario, TheShippedScenarioHasItsLoadInertiaAndSizedMotor) {
  const auto sc = load_scenario(sagmill::io::find_data_file("scenarios/mill-dem-comparison.toml"));
  ASSERT_TRUE(sc.dem_load && sc.inertia && sc.sized_motor && sc.dem_optimum);
  EXPECT_EQ(sc.setup.load.kind(), LoadKind::kMillCurve);
  // The target is n × the sweep's optimum, and the load there is the table's torque through
  // the gear.
  EXPECT_DOUBLE_EQ(sc.setup.target_speed, 30.0 * sc.dem_optimum->omega_rad_s);
  const double w_mill = sc.dem_optimum->omega_rad_s;
  EXPECT_DOUBLE_EQ(sc.setup.load.torque(0.0, sc.setup.target_speed),
                   sc.dem_load->curve->torque(w_mill) / (30.0 * 0.98));
  // J = rotor + mill / n², and the controller's M follows it.
  EXPECT_DOUBLE_EQ(sc.setup.motor.inertia_kg_m2, sc.inertia->motor_kg_m2);
  EXPECT_DOUBLE_EQ(sc.inertia->rotor_kg_m2, sc.sized_motor->rotor_inertia_kg_m2);
  EXPECT_NEAR(sc.setup.motor.model_gain(),
              sc.setup.motor.torque_constant() / sc.inertia->motor_kg_m2, 1e-15);
  EXPECT_GT(sc.setup.motor.inertia_kg_m2, 1e5 * 0.01);  // five orders above the paper's
  // The sized motor holds the load's peak on the way up from rest.
  EXPECT_EQ(reach_verdict(sc, sc.setup.motor), "");
  MotorParams paper;
  paper.frame = SpeedFrame::kMechanical;
  EXPECT_NE(reach_verdict(sc, paper).find("24 N m"), std::string::npos);
}

TEST(DemScenario, TheTableMustComeFromTheNamedSweepAndHoldTheCaseAndTarget) {
  sagmill::test::TempDir dir;
  // A sweep config that differs from the one the table came from (its base config named
  // by an absolute path: another text, another hash).
  std::string sweep_text =
      sagmill::io::read_file(sagmill::test::data_path("sweeps/drive-load.toml"));
  const std::string rel = "config = \"dem-slice.toml\"";
  ASSERT_NE(sweep_text.find(rel), std::string::npos);
  sweep_text.replace(sweep_text.find(rel), rel.size(),
                     "config = \"" + sagmill::test::data_path("sweeps/dem-slice.toml") + "\"");
  sagmill::io::write_file_atomically(dir / "edited.toml", sweep_text);
  sagmill::io::write_file_atomically(
      dir / "s.toml", dem_scenario("size_mm = 75.0\nnumber = 10000\n", "",
                                   "sweep = \"" + (dir / "edited.toml").string() + "\"\n"));
  std::string msg = sagmill::test::error_of([&] { load_scenario(dir / "s.toml"); });
  EXPECT_NE(msg.find("config_hash"), std::string::npos) << msg;
  EXPECT_NE(msg.find("edited.toml"), std::string::npos) << msg;
  // A case the table does not hold: the message names the one it does.
  msg = message_of(dem_scenario("size_mm = 90.0\nnumber = 7500\n", ""));
  EXPECT_NE(msg.find("(75, 10000)"), std::string::npos) << msg;
  // A target whose mill speed lies outside the table's 0.2–1.7 rad/s.
  msg = message_of(
      "[target]\nspeed_rad_s = 60.0\nsize_mm = 75.0\nnumber = 10000\n[motor]\nspeed_frame = "
      "\"mechanical\"\n[load]\ntype = \"dem\"\nfile = \"" +
      sagmill::test::data_path("loads/drive-load/nz_curves.csv") + "\"\n");
  EXPECT_NE(msg.find("outside the DEM table's speeds"), std::string::npos) << msg;
  // A sized motor's parameters are the rule's, not the file's.
  msg = message_of(dem_scenario("size_mm = 75.0\nnumber = 10000\n",
                                "voltage_limit_v = 563.4\npole_pairs = 4\n[motor.sizing]\n"));
  EXPECT_NE(msg.find("motor.pole_pairs"), std::string::npos) << msg;
}

TEST(Scenario, TimeTableFromACsvNextToTheScenario) {
  sagmill::test::TempDir dir;
  sagmill::io::write_file_atomically(dir / "load.csv", "# comment\nt_s,torque_n_m\n0,0\n1,2\n");
  sagmill::io::write_file_atomically(dir / "s.toml",
                                     "[load]\ntype = \"table\"\nfile = \"load.csv\"\n");
  const auto sc = load_scenario(dir / "s.toml");
  EXPECT_EQ(sc.setup.load.kind(), LoadKind::kTableTime);
  EXPECT_DOUBLE_EQ(sc.setup.load.torque(0.25, 0.0), 0.5);
  EXPECT_EQ(sc.setup.load.breakpoints().size(), 2u);
}

TEST(Scenario, BadInputIsAClearInputError) {
  EXPECT_NE(message_of("[motor]\ninertia_kg_m2 = 0.0\n").find("motor.inertia_kg_m2"),
            std::string::npos);
  EXPECT_NE(message_of("[motor]\ninertia_kg_m2 = -0.01\n").find("inertia_kg_m2"),
            std::string::npos);
  EXPECT_NE(message_of("[controller]\nsample_period_s = 0.0\n").find("controller.sample_period_s"),
            std::string::npos);
  EXPECT_NE(message_of("[[run]]\ncontroller = \"fuzzy\"\n").find("traditional"), std::string::npos);
  EXPECT_NE(message_of("[load]\ntype = \"table\"\nfile = \"/no/such.csv\"\n").find("/no/such.csv"),
            std::string::npos);
  EXPECT_NE(message_of("[motor]\nflux_wbb = 0.2\n").find("did you mean"), std::string::npos);
  EXPECT_NE(message_of("[scenario]\nstart_at_target = true\ninitial_speed_rad_s = 3.0\n")
                .find("not both"),
            std::string::npos);
}

TEST(Scenario, TargetsOutsideTheMotorsReachAreRejected) {
  // Back-EMF at the default target: p w_m psi = 48.5 * 0.2 V (electrical frame).
  EXPECT_NE(message_of("[motor]\nvoltage_limit_v = 5.0\n").find("outside the motor's reach"),
            std::string::npos);
  EXPECT_NE(message_of("[motor]\nmax_speed_rad_s = 5.0\n").find("outside the motor's reach"),
            std::string::npos);
  // A load the current limit cannot hold: 30 N m > 1.2 N m/A * 20 A.
  EXPECT_NE(message_of("[load]\ntype = \"constant\"\ntorque_n_m = 30.0\n")
                .find("outside the motor's reach"),
            std::string::npos);
  EXPECT_NE(message_of("[target]\nspeed_rad_s = 1e4\n").find("outside the motor's reach"),
            std::string::npos);
}

}  // namespace
