// The charge's moment of inertia about the drum axis against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/dem/measure/axial_inertia.hpp"

namespace {

using namespace sagmill::dem;

void add(ParticleData& p, double x, double y, double z, double r, double m) {
  p.push_back({x, y, z}, {0, 0, 0}, {0, 0, 0}, r, m, 0.4 * m * r * r, 0,
              static_cast<std::uint64_t>(p.size()));
}

TEST(AxialInertia, ASphereOnTheAxisHasItsOwnMomentTwoFifthsMRSquared) {
  ParticleData p;
  add(p, 0.0, 0.0, 1.7, 0.05, 2.0);
  const auto a = axial_inertia(p);
  EXPECT_DOUBLE_EQ(a.mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(a.inertia_kg_m2, 0.4 * 2.0 * 0.05 * 0.05);
  EXPECT_DOUBLE_EQ(a.own_inertia_kg_m2, a.inertia_kg_m2);
  EXPECT_DOUBLE_EQ(a.centre_of_mass_radius_m, 0.0);
}

TEST(AxialInertia, ParallelAxisPerParticleAndTheAxialPositionDoesNotCount) {
  ParticleData p;
  add(p, 3.0, 0.0, 0.1, 0.1, 1.0);
  add(p, 0.0, -2.0, 3.9, 0.2, 3.0);
  const auto a = axial_inertia(p);
  const double own = 0.4 * (1.0 * 0.01 + 3.0 * 0.04);
  EXPECT_NEAR(a.inertia_kg_m2, 1.0 * 9.0 + 3.0 * 4.0 + own, 1e-12);
  EXPECT_NEAR(a.own_inertia_kg_m2, own, 1e-15);
  EXPECT_NEAR(a.radius_of_gyration_m, std::sqrt(a.inertia_kg_m2 / 4.0), 1e-12);
  // Centre of mass (0.75, -1.5).
  EXPECT_NEAR(a.centre_of_mass_radius_m, std::hypot(0.75, -1.5), 1e-12);
  EXPECT_EQ(a.particles, 2u);
}

TEST(AxialInertia, ARingOfParticlesIsNMRSquaredWithItsCentreOnTheAxis) {
  ParticleData p;
  const int n = 36;
  const double R = 2.5, m = 0.7, r = 0.03;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    add(p, R * std::cos(a), R * std::sin(a), 0.2 * i, r, m);
  }
  const auto a = axial_inertia(p);
  EXPECT_NEAR(a.inertia_kg_m2, n * m * (R * R + 0.4 * r * r), 1e-9);
  EXPECT_NEAR(a.centre_of_mass_radius_m, 0.0, 1e-12);
  EXPECT_LT(a.radius_of_gyration_m, R + r);
}

TEST(AxialInertia, NoParticlesGiveZeros) {
  const auto a = axial_inertia(ParticleData{});
  EXPECT_EQ(a.mass_kg, 0.0);
  EXPECT_EQ(a.inertia_kg_m2, 0.0);
  EXPECT_EQ(a.radius_of_gyration_m, 0.0);
}

}  // namespace
