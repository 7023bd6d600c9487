// Filling a mill: packing and factory, fill report against closed forms, determinism,
// mixed charges, zero power at rest, and the drum power identity Σ F·v_wall = T_z·ω.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mill_test_util.hpp"
#include "sagmill/dem/drum/cylinder_wall.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expect_inside_and_apart(const Mill& m) {
  const ParticleData& p = m.simulation().particles();
  double worst_pair = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i], p.y[i]);
    EXPECT_LT(rho, m.radius_m()) << i;
    EXPECT_GT(p.z[i], 0.0);
    EXPECT_LT(p.z[i], m.length_m());
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double d = norm(p.position(i) - p.position(j));
      worst_pair = std::max(worst_pair, (p.radius[i] + p.radius[j] - d) / p.radius[i]);
    }
  }
  EXPECT_LT(worst_pair, 0.05);  // settled contacts only (overlap < 5 % of a radius)
}

TEST(MillFill, PackingSettlesAndReportsTheFillFraction) {
  Mill m(test::small_mill());
  m.fill();
  const FillReport r = m.fill_report();
  const DrumParameters d = m.spec().drum;
  const double solid = 150 * kPi * std::pow(0.04, 3) / 6.0;
  EXPECT_EQ(r.inserted, 150u);
  EXPECT_EQ(r.method, "packing");
  EXPECT_NEAR(r.drum_volume_m3, drum_volume(d), 1e-12);
  EXPECT_NEAR(r.solid_volume_m3, solid, 1e-12);
  EXPECT_NEAR(r.solid_fraction, solid / drum_volume(d), 1e-12);
  EXPECT_NEAR(r.bulk_fraction, solid / 0.6 / drum_volume(d), 1e-12);
  EXPECT_NEAR(r.charge_mass_kg, 2678.0 * solid, 1e-9);
  EXPECT_TRUE(r.settled);
  EXPECT_LT(r.kinetic_energy_j, 1e-3 * r.charge_mass_kg);
  expect_inside_and_apart(m);
  // At rest the charge lies in the bottom: centre of mass below the axis, near x = 0.
  const ChargeState c = m.charge_state();
  EXPECT_LT(c.centre_of_mass.y, -0.3);
  EXPECT_LT(std::abs(c.centre_of_mass.x), 0.05);
  EXPECT_NE(m.mesh(), nullptr);
}

TEST(MillFill, SameSeedSameChargeBitForBit) {
  MillSpec s = test::small_mill(60);
  s.charge.settle_max_time_s = 0.3;
  Mill a(s), b(s);
  a.fill();
  b.fill();
  s.charge.seed = 8;
  Mill c(s);
  c.fill();
  const ParticleData &pa = a.simulation().particles(), &pb = b.simulation().particles();
  bool differs = false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const std::size_t j = a.simulation().index_of(i), k = b.simulation().index_of(i);
    EXPECT_EQ(pa.x[j], pb.x[k]);
    EXPECT_EQ(pa.y[j], pb.y[k]);
    EXPECT_EQ(pa.z[j], pb.z[k]);
    const std::size_t l = c.simulation().index_of(i);
    differs = differs || pa.x[j] != c.simulation().particles().x[l];
  }
  EXPECT_TRUE(differs);
}

TEST(MillFill, FactoryInsertsNearTheRoofWithoutOverlapAndSettles) {
  MillSpec s = test::small_mill(80);
  s.charge.fill_method = "factory";
  s.charge.factory_rate_per_s = 400.0;
  Mill m(s);
  m.fill();
  const FillReport r = m.fill_report();
  EXPECT_EQ(r.inserted, 80u);
  EXPECT_EQ(r.method, "factory");
  // Rate-limited: 80 particles at 400/s need at least 0.2 s of insertion.
  EXPECT_GT(r.settle_time_s, 0.2);
  EXPECT_TRUE(r.settled);
  expect_inside_and_apart(m);
  EXPECT_LT(m.charge_state().centre_of_mass.y, -0.3);
}

TEST(MillFill, MixedChargeHasTheBallsAsked) {
  MillSpec s = test::small_mill(100);
  s.charge.ball_count = 12;
  s.charge.ball_diameter_m = 0.03;
  s.charge.settle_max_time_s = 0.2;
  s.charge.settle_min_time_s = 0.0;
  Mill m(s);
  m.fill();
  const ParticleData& p = m.simulation().particles();
  int balls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] == m.ball_material()) {
      ++balls;
      EXPECT_DOUBLE_EQ(p.radius[i], 0.015);
      EXPECT_NEAR(p.mass[i], 7850.0 * kPi * std::pow(0.03, 3) / 6.0, 1e-9);
    } else {
      EXPECT_DOUBLE_EQ(p.radius[i], 0.02);
    }
  }
  EXPECT_EQ(balls, 12);
  EXPECT_EQ(m.fill_report().ball_count, 12u);
}

// The drawn sizes against the truncated Gates–Gaudin–Schuhmann distribution they are drawn
// from: the mass fraction finer than d is (d^m − a^m) / (b^m − a^m), checked at three sizes
// within 4 standard errors of a mass-weighted fraction of 40,000 draws.
TEST(MillFill, OreSizesFollowTheSchuhmannDistribution) {
  for (const double m : {0.5, 1.0, 3.0}) {
    ChargeSpec q;
    q.ore_count = 40000;
    q.ore_diameter_m = 0.05;
    q.ore_diameter_max_m = 0.1;
    q.ore_size_exponent = m;
    q.seed = 3;
    const std::vector<double> d = ore_diameters(q);
    ASSERT_EQ(d.size(), q.ore_count);
    double total = 0.0;
    for (const double di : d) {
      ASSERT_GE(di, 0.05);
      ASSERT_LE(di, 0.1);
      total += di * di * di;
    }
    for (const double cut : {0.06, 0.075, 0.09}) {
      double finer = 0.0, w2 = 0.0;
      for (const double di : d) {
        const double w = di * di * di / total;
        w2 += w * w;
        if (di < cut) finer += w;
      }
      const double expected =
          (std::pow(cut, m) - std::pow(0.05, m)) / (std::pow(0.1, m) - std::pow(0.05, m));
      // The standard error of a weighted fraction: sqrt(F (1 − F) Σ w²).
      const double se = std::sqrt(expected * (1.0 - expected) * w2);
      EXPECT_NEAR(finer, expected, 4.0 * se) << "m = " << m << ", d < " << cut;
    }
    EXPECT_EQ(ore_diameters(q), d);  // seeded
    q.seed = 4;
    EXPECT_NE(ore_diameters(q), d);
  }
  ChargeSpec one;
  one.ore_count = 5;
  EXPECT_EQ(ore_diameters(one), std::vector<double>(5, one.ore_diameter_m));
}

TEST(MillFill, ADistributedChargeFillsWithItsSizesAndTheSmallestSetsTheTimeStep) {
  MillSpec s = test::small_mill(100);
  s.charge.ore_diameter_m = 0.03;
  s.charge.ore_diameter_max_m = 0.05;
  s.charge.settle_max_time_s = 0.3;
  Mill m(s);
  m.fill();
  const ParticleData& p = m.simulation().particles();
  std::vector<double> d;
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    d.push_back(2.0 * p.radius[i]);
    solid += kPi * std::pow(2.0 * p.radius[i], 3) / 6.0;
  }
  std::vector<double> drawn = ore_diameters(s.charge);
  std::sort(d.begin(), d.end());
  std::sort(drawn.begin(), drawn.end());
  ASSERT_EQ(d.size(), drawn.size());
  for (std::size_t k = 0; k < d.size(); ++k)
    EXPECT_NEAR(d[k], drawn[k], 1e-15);
  EXPECT_NEAR(m.fill_report().solid_volume_m3, solid, 1e-12);
  expect_inside_and_apart(m);
  // The Rayleigh time is the smallest sphere's: R sqrt(ρ/G) π / (0.1631 ν + 0.8766).
  const Material& ore = m.simulation().materials()[m.ore_material()];
  const double r_min = 0.5 * d.front();
  EXPECT_NEAR(
      m.simulation().rayleigh_time(),
      kPi * r_min * std::sqrt(ore.density / ore.shear_modulus) / (0.1631 * ore.poisson + 0.8766),
      1e-12);
}

TEST(MillFill, AtZeroSpeedThePowerIsZero) {
  MillSpec s = test::small_mill(100);
  s.speed = OmegaSchedule::constant(0.0);
  Mill m(s);
  m.fill();
  m.rotate(0.2, 0.01);
  ASSERT_FALSE(m.history().empty());
  for (const MillSample& x : m.history()) {
    EXPECT_EQ(x.power_w, 0.0);
    EXPECT_EQ(x.omega_rad_s, 0.0);
  }
  EXPECT_EQ(m.contact_power_w(), 0.0);
  EXPECT_GT(m.simulation().wall_contact_count(), 0u);  // the charge does press on the drum
}

TEST(MillFill, ContactPowerEqualsTorqueTimesOmegaWithoutRollingResistance) {
  MillSpec s = test::small_mill(100);
  s.materials = test::table1(test::pair(0.5, 0.5, 0.0));
  s.simulation.model.rolling = "none";
  s.speed = OmegaSchedule::ramp(0.0, 3.0, 0.0, 0.2);
  Mill m(s);
  m.fill();
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 40; ++k) {
    m.advance(20);
    worst = std::max(worst, std::abs(m.power_mismatch_w()));
    largest = std::max(largest, std::abs(m.drum_power_w()));
  }
  EXPECT_GT(largest, 1.0);  // watts: the drum does drive the charge
  EXPECT_LT(worst, 1e-9 * largest);
  EXPECT_GT(m.drum_angle_rad(), 0.0);
}

TEST(MillFill, CallerDrivesTheSpeedStepByStep) {
  MillSpec s = test::small_mill(60);
  s.charge.settle_max_time_s = 0.2;
  s.charge.settle_min_time_s = 0.0;
  s.driven = true;
  s.speed = OmegaSchedule::constant(0.0);
  Mill m(s);
  m.fill();
  EXPECT_EQ(m.omega(), 0.0);
  // A controller ramps ω by 1 rad/s² from the hook.
  m.set_control_hook([](Mill& mill, double t) { mill.set_omega(1.0 * t); });
  const double dt = m.simulation().time_step();
  m.advance(1000);
  const double t = m.time_s();
  EXPECT_NEAR(t, 1000 * dt, 1e-9);
  EXPECT_NEAR(m.omega(), t, 1e-12);
  // θ = ∫ ω dt of the held-per-step ω: between the exact t²/2 and t²/2 − t·dt.
  EXPECT_LE(m.drum_angle_rad(), 0.5 * t * t + 1e-12);
  EXPECT_GE(m.drum_angle_rad(), 0.5 * t * t - t * dt - 1e-12);
}

// Every drum wall reads the mill's one DrumMotion (no copy to keep in step): the mesh
// drum, and the cylinder drum's shell and both end plates. A speed the caller sets between
// steps is the walls' speed at once, and the first step after it turns the drum at it.
TEST(MillFill, EveryDrumWallReadsTheMillsMotion) {
  for (const char* wall : {"mesh", "cylinder"}) {
    SCOPED_TRACE(wall);
    MillSpec s = test::small_mill(20);
    s.wall_type = wall;
    s.drum.end_walls = true;
    s.charge.settle_max_time_s = 0.0;
    s.charge.settle_min_time_s = 0.0;
    Mill m(s);
    Simulation& sim = m.simulation();
    ASSERT_EQ(sim.wall_count(), std::string(wall) == "mesh" ? 1u : 3u);
    for (std::size_t k = 0; k < sim.wall_count(); ++k) {
      const Wall& w = sim.wall(k);
      const DrumMotion* seen = nullptr;
      if (const auto* mesh = dynamic_cast<const MeshDrumWall*>(&w)) seen = &mesh->motion();
      if (const auto* shell = dynamic_cast<const CylinderWall*>(&w)) seen = &shell->motion();
      if (const auto* plate = dynamic_cast<const EndPlate*>(&w)) seen = &plate->motion();
      EXPECT_EQ(seen, &m.motion()) << "wall " << k;
    }
    m.fill();
    m.set_omega(2.5);
    EXPECT_EQ(m.motion().omega(), 2.5);
    EXPECT_TRUE(m.motion().driven());
    const double theta = m.drum_angle_rad();
    m.advance(1);
    EXPECT_EQ(m.drum_angle_rad(), theta + 2.5 * m.time_s());
  }
}

TEST(MillFill, FillTwiceOrTurnBeforeFillingIsAnError) {
  MillSpec s = test::small_mill(20);
  s.charge.settle_max_time_s = 0.0;
  s.charge.settle_min_time_s = 0.0;
  Mill m(s);
  EXPECT_THROW(m.advance(1), InputError);
  m.fill();
  EXPECT_THROW(m.fill(), InputError);
  EXPECT_THROW(m.rotate(-1.0, 0.01), InputError);
}

}  // namespace
}  // namespace sagmill::dem

namespace sagmill::dem {
namespace {

TEST(MillFill, SameResultOnOneAndTwoThreads) {
  MillSpec s = test::small_mill(120);
  s.charge.settle_max_time_s = 0.3;
  s.speed = OmegaSchedule::ramp(0.0, 3.0, 0.0, 0.1);
  const int saved = omp_get_max_threads();
  std::vector<std::vector<double>> runs;
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Mill m(s);
    m.fill();
    m.rotate(0.2, 0.05);
    std::vector<double> v;
    const ParticleData& p = m.simulation().particles();
    for (std::size_t id = 0; id < p.size(); ++id) {
      const std::size_t i = m.simulation().index_of(id);
      v.insert(v.end(), {p.x[i], p.y[i], p.z[i], p.vx[i]});
    }
    v.push_back(m.drum_power_w());
    runs.push_back(v);
  }
  omp_set_num_threads(saved);
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k)
    ASSERT_EQ(runs[0][k], runs[1][k]) << k;
}

}  // namespace
}  // namespace sagmill::dem
