// Slices of the mill from a config: [slice] periodic = true builds an open drum of the
// slice's length with an overhang, turns on the engine's periodic z over [0, ℓ), scales
// the full drum's charge by ℓ / L and fills the slice inside [0, ℓ); bad slice settings
// are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "mill_test_util.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

using test::spec_from;

std::string error_of(const std::string& text) {
  try {
    Mill m(spec_from(text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A Φ1 × 1.2 m drum of 8 lifters; 1000 × 40 mm ore over the full length.
const char* kDrum = R"(
[drum]
diameter_m = 1.0
length_m = 1.2
shell_segments = 96
axial_segments = 8
[drum.lifters]
count = 8
height_m = 0.05
top_width_m = 0.05
[charge]
ore_count = 1000
ore_size_mm = 40
seed = 3
settle_max_s = 0.3
[speed]
omega_rad_s = 3.0
)";

TEST(MillSlice, PeriodicSliceIsAnOpenDrumWithTheChargeScaledToTheSameFill) {
  const MillSpec s =
      spec_from(std::string(kDrum) + "[slice]\nenabled = true\nlength_m = 0.3\nperiodic = true\n");
  EXPECT_DOUBLE_EQ(s.drum.length_m, 1.2);  // the spec keeps the full drum
  EXPECT_EQ(s.charge.ore_count, 1000u);
  const DrumParameters d = simulated_drum(s);
  EXPECT_DOUBLE_EQ(d.length_m, 0.3);
  EXPECT_FALSE(d.end_walls);
  // Overhang: largest radius + the mill's default skin (half a diameter).
  EXPECT_DOUBLE_EQ(d.axial_overhang_m, 0.02 + 0.02);
  // Same axial segment length as the full drum (0.15 m) over 0.3 + 2 × 0.04 m.
  EXPECT_EQ(d.axial_segments, 3);
  EXPECT_EQ(simulated_charge(s).ore_count, 250u);
  // The mesh is open at both ends and spans the overhang.
  ASSERT_FALSE(s.mesh.empty());
  EXPECT_FALSE(s.mesh.is_closed());
  EXPECT_NEAR(s.mesh.bounds().min.z, -0.04, 1e-12);
  EXPECT_NEAR(s.mesh.bounds().max.z, 0.34, 1e-12);

  Mill m(s);
  EXPECT_TRUE(m.periodic());
  EXPECT_TRUE(m.simulation().settings().periodic_z.enabled);
  EXPECT_DOUBLE_EQ(m.simulation().settings().periodic_z.lo, 0.0);
  EXPECT_DOUBLE_EQ(m.simulation().settings().periodic_z.hi, 0.3);
  EXPECT_DOUBLE_EQ(m.length_m(), 0.3);
  EXPECT_DOUBLE_EQ(m.full_drum_factor(), 4.0);
  const FillReport before = m.fill_report();
  // The slice's fill fractions are the full drum's.
  Mill full(spec_from(kDrum));
  EXPECT_NEAR(before.solid_fraction, full.fill_report().solid_fraction, 1e-12);
  EXPECT_NEAR(before.charge_mass_kg * 4.0, full.fill_report().charge_mass_kg, 1e-9);
  EXPECT_EQ(before.ore_count, 250u);
  EXPECT_EQ(before.full_ore_count, 1000u);
  EXPECT_DOUBLE_EQ(before.full_drum_length_m, 1.2);

  m.fill();
  const ParticleData& p = m.simulation().particles();
  ASSERT_EQ(p.size(), 250u);
  const double* ref = m.simulation().neighbor_list().reference_z();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(ref[i], 0.0);
    EXPECT_LT(ref[i], 0.3);
    EXPECT_LT(std::hypot(p.x[i], p.y[i]), 0.5);
  }
}

TEST(MillSlice, ChargeScalingRoundsAndKeepsAtLeastOneOfEachKind) {
  MillSpec s;
  s.drum.length_m = 4.0;
  s.slice = true;
  s.slice_length_m = 0.5;
  s.charge.ore_count = 10001;  // × 1/8 = 1250.125 → 1250
  s.charge.ball_count = 3;     // × 1/8 = 0.375 → at least 1
  const ChargeSpec q = simulated_charge(s);
  EXPECT_EQ(q.ore_count, 1250u);
  EXPECT_EQ(q.ball_count, 1u);
  s.charge.ball_count = 0;
  EXPECT_EQ(simulated_charge(s).ball_count, 0u);
  s.charge.ore_count = 10004;  // 1250.5 → 1251 (to nearest, halves away from zero)
  EXPECT_EQ(simulated_charge(s).ore_count, 1251u);
  s.slice = false;
  EXPECT_EQ(simulated_charge(s).ore_count, 10004u);
}

TEST(MillSlice, FactoryFillOfAPeriodicSlicePlacesEverySphereInside) {
  MillSpec s =
      spec_from(std::string(kDrum) + "[slice]\nenabled = true\nlength_m = 0.3\nperiodic = true\n");
  s.charge.fill_method = "factory";
  s.wall_type = "cylinder";
  Mill m(s);
  m.fill();
  const ParticleData& p = m.simulation().particles();
  ASSERT_EQ(p.size(), 250u);
  const double* ref = m.simulation().neighbor_list().reference_z();
  const double skin = m.simulation().skin();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(ref[i], 0.0);
    EXPECT_LT(ref[i], 0.3);
    EXPECT_GT(p.z[i], -skin);
    EXPECT_LT(p.z[i], 0.3 + skin);
  }
  EXPECT_EQ(m.simulation().wall_count(), 1u);  // the cylinder, no end plates
}

TEST(MillSlice, BadSliceSettingsAreRefusedByName) {
  const std::string no_slice = error_of(std::string(kDrum) + "[slice]\nperiodic = true\n");
  EXPECT_NE(no_slice.find("slice.periodic"), std::string::npos) << no_slice;
  EXPECT_NE(no_slice.find("enabled = true"), std::string::npos) << no_slice;
  const std::string too_long =
      error_of(std::string(kDrum) + "[slice]\nenabled = true\nlength_m = 2.0\nperiodic = true\n");
  EXPECT_NE(too_long.find("length_m"), std::string::npos) << too_long;
  EXPECT_NE(too_long.find("longer than the drum"), std::string::npos) << too_long;
  // 0.15 m holds fewer than 3 grid cells of 40 mm + 20 mm skin (0.18 m).
  const std::string too_short =
      error_of(std::string(kDrum) + "[slice]\nenabled = true\nlength_m = 0.15\nperiodic = true\n");
  EXPECT_NE(too_short.find("length_m"), std::string::npos) << too_short;
  EXPECT_NE(too_short.find("0.18"), std::string::npos) << too_short;
  MillSpec s;
  s.periodic = true;
  EXPECT_THROW(Mill{s}, InputError);
}

}  // namespace
}  // namespace sagmill::dem
