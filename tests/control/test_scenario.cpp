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
  const auto sc = load_scenario(sagmill::io::find_data_file("scenarios/mill-drive.toml"));
  EXPECT_EQ(sc.setup.load.kind(), LoadKind::kTableSpeed);
  EXPECT_EQ(sc.setup.motor.frame, SpeedFrame::kMechanical);
  EXPECT_EQ(sc.setup.current_loop.mode, CurrentMode::kPiLoop);
  // Mill speed 1.1 rad/s lies halfway between the rows (0.8, 8.0) and (1.4, 11.0).
  EXPECT_NEAR(sc.setup.load.torque(0.0, 30.0 * 1.1), 9.5 / 30.0, 1e-12);
  EXPECT_NEAR(sc.setup.load.d_torque_d_speed(0.0, 30.0 * 1.1), 3.0 / 0.6 / 30.0 / 30.0, 1e-12);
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
