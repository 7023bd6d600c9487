// An axially periodic slice is a piece of the middle of a long drum: a slice of length ℓ
// and one of 2ℓ with twice the particles (the same fill) give the same power per metre and
// the same charge centre of mass within statistical error; every particle stays in the
// drum and inside [0, ℓ) (at the list rebuilds; between them within a skin of it), and
// particles do cross the periodic boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mill_test_util.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/measure/batch_means.hpp"

namespace sagmill::dem {
namespace {

// Φ1 × 1.2 m lifter-less drum (analytic cylinder), 1000 × 40 mm ore over the full length,
// μ = 0.8, 3 rad/s (0.68 of critical).
MillSpec slice_of(double length_m, const std::string& wall) {
  MillSpec s = test::small_mill(1000, 0.8);
  s.drum.length_m = 1.2;
  s.drum.axial_segments = 8;
  s.drum.lifters.count = 0;
  s.wall_type = wall;
  s.slice = true;
  s.slice_length_m = length_m;
  s.periodic = true;
  s.charge.settle_max_time_s = 2.0;
  s.speed = OmegaSchedule::ramp(0.0, 3.0, 0.0, 0.3);
  return s;
}

struct SliceRun {
  MeanWithError power_per_m, x_cm, y_cm;
  std::size_t particles = 0, crossings = 0;
  bool inside = true;
  double rho_max = 0.0;
};

SliceRun run(double length_m, const std::string& wall, double transient_s, double sample_s) {
  Mill m(slice_of(length_m, wall));
  m.fill();
  m.rotate(transient_s, transient_s);
  const Simulation& sim = m.simulation();
  const ParticleData& p = sim.particles();
  SliceRun r;
  r.particles = p.size();
  std::vector<double> pw, x, y;
  std::vector<double> z_last(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    z_last[p.id[i]] = p.z[i];
  const double every = 0.01;
  for (int k = 0; k < std::round(sample_s / every); ++k) {
    m.rotate(every, every);
    pw.push_back(m.drum_power_w() / length_m);
    const ChargeState c = m.charge_state();
    x.push_back(c.centre_of_mass.x);
    y.push_back(c.centre_of_mass.y);
    const double* ref = sim.neighbor_list().reference_z();
    for (std::size_t i = 0; i < p.size(); ++i) {
      r.inside = r.inside && ref[i] >= 0.0 && ref[i] < length_m && p.z[i] > -sim.skin() &&
                 p.z[i] < length_m + sim.skin();
      r.rho_max = std::max(r.rho_max, std::hypot(p.x[i], p.y[i]));
      if (std::abs(p.z[i] - z_last[p.id[i]]) > 0.5 * length_m) ++r.crossings;
      z_last[p.id[i]] = p.z[i];
    }
  }
  r.power_per_m = batch_means(pw);
  r.x_cm = batch_means(x);
  r.y_cm = batch_means(y);
  return r;
}

TEST(ValidatePeriodicSlice, TwiceTheLengthWithTwiceTheParticlesGivesTheSamePowerPerMetre) {
  const SliceRun a = run(0.3, "cylinder", 1.0, 6.0);
  const SliceRun b = run(0.6, "cylinder", 1.0, 6.0);
  EXPECT_EQ(a.particles, 250u);
  EXPECT_EQ(b.particles, 500u);
  auto check = [](const char* what, const MeanWithError& u, const MeanWithError& v, double floor) {
    const double e = std::hypot(u.standard_error, v.standard_error);
    std::printf("[measured] %s: slice 0.3 m %.4g ± %.2g, slice 0.6 m %.4g ± %.2g\n", what, u.mean,
                u.standard_error, v.mean, v.standard_error);
    EXPECT_NEAR(u.mean, v.mean, 4.0 * e + floor) << what;
  };
  check("power per metre (W/m)", a.power_per_m, b.power_per_m, 0.03 * b.power_per_m.mean);
  check("x_cm (m)", a.x_cm, b.x_cm, 0.005);
  check("y_cm (m)", a.y_cm, b.y_cm, 0.005);
  std::printf("[measured] boundary crossings over 6 s: %zu (0.3 m), %zu (0.6 m)\n", a.crossings,
              b.crossings);
  EXPECT_GT(a.power_per_m.mean, 0.0);
  EXPECT_GT(a.x_cm.mean, 0.01);  // dragged up on the rising (+x) side
  EXPECT_TRUE(a.inside);
  EXPECT_TRUE(b.inside);
  EXPECT_GT(a.crossings, 0u);
  EXPECT_LT(a.rho_max, 0.5);
}

// The mesh wall with lifters and its open, overhanging ends: the slice runs, no sphere
// leaves the drum or the box, and the drum draws power.
TEST(ValidatePeriodicSlice, MeshSliceWithLiftersKeepsTheChargeInside) {
  MillSpec s = slice_of(0.3, "mesh");
  s.drum.lifters.count = 8;
  Mill m(s);
  m.fill();
  m.rotate(1.5, 0.5);
  const Simulation& sim = m.simulation();
  const ParticleData& p = sim.particles();
  const double* ref = sim.neighbor_list().reference_z();
  double rho_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(ref[i], 0.0);
    EXPECT_LT(ref[i], 0.3);
    rho_max = std::max(rho_max, std::hypot(p.x[i], p.y[i]));
  }
  EXPECT_LT(rho_max, 0.5);
  EXPECT_GT(m.drum_power_w(), 0.0);
}

}  // namespace
}  // namespace sagmill::dem
