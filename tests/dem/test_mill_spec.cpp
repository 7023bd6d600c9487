// The Mill API: config reading, bad charge/fill inputs, fill reports, deterministic filling.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "mill_test_util.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

using test::spec_from;

std::string error_of(const std::string& text) {
  try {
    const MillSpec s = spec_from(text);
    Mill m(s);
    m.fill();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A small drum: Φ1 × 0.3 m, 8 lifters of 50 mm.
const char* kSmall = R"(
[drum]
diameter_m = 1.0
length_m = 0.3
shell_segments = 96
axial_segments = 2
[drum.lifters]
count = 8
height_m = 0.05
top_width_m = 0.05
[charge]
ore_count = 150
ore_size_mm = 40
seed = 7
[speed]
omega_rad_s = 2.0
)";

TEST(MillSpec, ReadsUnitsAtTheBoundary) {
  const MillSpec s = spec_from(std::string(kSmall) + "[slice]\nenabled = false\n");
  EXPECT_EQ(s.charge.ore_count, 150u);
  EXPECT_DOUBLE_EQ(s.charge.ore_diameter_m, 0.040);
  EXPECT_EQ(s.charge.ball_count, 0u);
  EXPECT_EQ(s.charge.fill_method, "packing");
  EXPECT_DOUBLE_EQ(s.speed.omega(10.0), 2.0);
  EXPECT_FALSE(s.driven);
  EXPECT_EQ(s.wall_type, "mesh");
  EXPECT_FALSE(s.mesh.empty());
  EXPECT_DOUBLE_EQ(s.drum.diameter_m, 1.0);
}

TEST(MillSpec, ASizeDistributionIsReadInMillimetres) {
  std::string text = kSmall;
  text.replace(text.find("seed = 7\n"), 9,
               "seed = 7\nore_size_max_mm = 60\nore_size_exponent = 0.5\n");
  const MillSpec s = spec_from(text);
  EXPECT_DOUBLE_EQ(s.charge.ore_diameter_m, 0.040);
  EXPECT_DOUBLE_EQ(s.charge.ore_diameter_max_m, 0.060);
  EXPECT_DOUBLE_EQ(s.charge.ore_size_exponent, 0.5);
  EXPECT_TRUE(s.charge.ore_polydisperse());
  EXPECT_DOUBLE_EQ(s.charge.largest_diameter_m(), 0.060);
  const MillSpec one = spec_from(kSmall);
  EXPECT_FALSE(one.charge.ore_polydisperse());
  EXPECT_DOUBLE_EQ(one.charge.largest_diameter_m(), 0.040);
}

TEST(MillSpec, BadInputsAreRefused) {
  EXPECT_NE(error_of("[charge]\nore_count = -1\n").find("ore_count"), std::string::npos);
  EXPECT_NE(error_of("[charge]\nore_size_mm = 0\n").find("ore_size_mm"), std::string::npos);
  EXPECT_NE(error_of("[charge]\nfill = \"pour\"\n").find("fill"), std::string::npos);
  EXPECT_NE(error_of("[charge]\nore_count = 0\n").find("empty"), std::string::npos);
  EXPECT_NE(error_of("[charge]\nore_material = \"gold\"\n").find("gold"), std::string::npos);
  EXPECT_NE(error_of("[drum]\nwall = \"sphere\"\n").find("wall"), std::string::npos);
  EXPECT_NE(error_of("[slice]\nperiodic = true\n").find("periodic"), std::string::npos);
  EXPECT_NE(error_of("[charge]\nsettle_ke_j_per_kg = 0\n").find("settle_ke"), std::string::npos);
  EXPECT_NE(error_of("[charge]\nore_size_mm = 60\nore_size_max_mm = 60\n")
                .find("the largest ore size (60 mm) must exceed ore_size_mm (60 mm)"),
            std::string::npos);
  EXPECT_NE(error_of("[charge]\nore_size_exponent = 2\n")
                .find("ore_size_exponent shapes a size distribution: give ore_size_max_mm too"),
            std::string::npos);
  EXPECT_NE(
      error_of("[charge]\nore_size_max_mm = 90\nore_size_exponent = 0\n").find("ore_size_exponent"),
      std::string::npos);
  // A misspelt key is caught by reject_unknown_keys.
  EXPECT_NE(error_of("[charge]\nore_cout = 5\n").find("ore_cout"), std::string::npos);
}

TEST(MillSpec, AChargeThatCannotFitIsRefusedWithItsFillFraction) {
  // 6000 × 40 mm in the Φ1 × 0.3 m drum: solid 0.201 m³ > the 0.6 bulk limit of 0.22 m³.
  std::string text = kSmall;
  text.replace(text.find("ore_count = 150"), 15, "ore_count = 3000");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("cannot fit"), std::string::npos) << e;
  EXPECT_NE(e.find("bulk fill"), std::string::npos) << e;
  EXPECT_NE(e.find("solid fill"), std::string::npos) << e;
  // Beyond the bulk volume outright.
  text.replace(text.find("ore_count = 3000"), 16, "ore_count = 9000");
  EXPECT_NE(error_of(text).find("exceeds the drum volume"), std::string::npos);
}

}  // namespace
}  // namespace sagmill::dem

namespace sagmill::dem {
namespace {

TEST(MillSpec, SpeedScheduleDrivenModeAndSkinDefault) {
  MillSpec s = spec_from(std::string(kSmall).replace(
      std::string(kSmall).find("[speed]"), 25,
      "[speed]\nmode = \"ramp\"\nomega_rad_s = 1.5\nramp_end_s = 2.0\n"));
  EXPECT_FALSE(s.driven);
  EXPECT_DOUBLE_EQ(s.speed.omega(1.0), 0.75);
  EXPECT_DOUBLE_EQ(s.simulation.skin_fraction, 0.5);  // the mill's default
  s = spec_from(std::string(kSmall).replace(std::string(kSmall).find("[speed]"), 25,
                                            "[speed]\nmode = \"driven\"\nomega_rad_s = 0.5\n"
                                            "[simulation]\nskin_fraction = 0.2\n"));
  EXPECT_TRUE(s.driven);
  EXPECT_DOUBLE_EQ(s.speed.omega(0.0), 0.5);
  EXPECT_DOUBLE_EQ(s.simulation.skin_fraction, 0.2);  // the user's value wins
}

TEST(MillSpec, CylinderWallHasNoMesh) {
  MillSpec s = spec_from(std::string(kSmall) + "");
  s.wall_type = "cylinder";
  s.charge.settle_max_time_s = 0.0;
  s.charge.settle_min_time_s = 0.0;
  Mill m(s);
  EXPECT_EQ(m.mesh(), nullptr);
  EXPECT_DOUBLE_EQ(m.radius_m(), 0.5);
  EXPECT_DOUBLE_EQ(m.inner_radius_m(), 0.5);
  EXPECT_NEAR(m.volume_m3(), 3.14159265358979 * 0.25 * 0.3, 1e-12);
}

}  // namespace
}  // namespace sagmill::dem
