// Each contact sub-model alone, against its defining formula.
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/dem/contact/contact_model.hpp"

namespace {

using namespace sagmill::dem;

TEST(HertzNormal, ForceStiffnessAndEnergyAgree) {
  const double e_star = 3.3e7, r = 0.02, d = 1e-3;
  const double root = HertzNormal::root(r, d);
  EXPECT_DOUBLE_EQ(root, std::sqrt(r * d));
  const double f = HertzNormal::force(e_star, root, d);
  EXPECT_NEAR(f, 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(d, 1.5), 1e-9 * f);
  // S_n is dF/dδ and F is dU/dδ: check both by central differences.
  const double h = 1e-9;
  const double df = (HertzNormal::force(e_star, HertzNormal::root(r, d + h), d + h) -
                     HertzNormal::force(e_star, HertzNormal::root(r, d - h), d - h)) /
                    (2 * h);
  EXPECT_NEAR(HertzNormal::tangent_stiffness(e_star, root) / df, 1.0, 1e-6);
  const double du =
      (HertzNormal::energy(e_star, r, d + h) - HertzNormal::energy(e_star, r, d - h)) / (2 * h);
  EXPECT_NEAR(du / f, 1.0, 1e-6);
}

TEST(HertzNormal, EffectiveModulusOfIdenticalAndRigidPartners) {
  EXPECT_DOUBLE_EQ(HertzNormal::effective_modulus(2e9, 0.3, 2e9, 0.3), 1e9 / (1 - 0.09));
  EXPECT_NEAR(HertzNormal::effective_modulus(1e7, 0.25, 1e300, 0.3), 1e7 / (1 - 0.0625), 1e-3);
}

TEST(RestitutionDamping, BetaMatchesDefinition) {
  EXPECT_EQ(RestitutionDamping::beta(1.0), 0.0);
  const double l = std::log(0.5);
  EXPECT_DOUBLE_EQ(RestitutionDamping::beta(0.5), l / std::sqrt(l * l + M_PI * M_PI));
  EXPECT_LT(RestitutionDamping::beta(0.1), RestitutionDamping::beta(0.9));
  const double b = RestitutionDamping::beta(0.5);
  EXPECT_NEAR(RestitutionDamping::coefficient(b, 4e5, 0.3),
              -2.0 * std::sqrt(5.0 / 6.0) * b * std::sqrt(4e5 * 0.3), 1e-12);
  EXPECT_GT(RestitutionDamping::coefficient(b, 4e5, 0.3), 0.0);
}

TEST(MindlinTangential, RotationKeepsLengthAndLandsInPlane) {
  Vec3 spring{1e-4, 2e-4, -3e-4};
  const double len = norm(spring);
  const Vec3 n = Vec3{0.3, -0.4, 0.866} / norm(Vec3{0.3, -0.4, 0.866});
  MindlinTangential::rotate_into_plane(spring, n);
  EXPECT_NEAR(dot(spring, n), 0.0, 1e-18);
  EXPECT_NEAR(norm(spring), len, 1e-16);
  Vec3 zero{};
  MindlinTangential::rotate_into_plane(zero, n);
  EXPECT_EQ(norm(zero), 0.0);
}

TEST(MindlinTangential, StickingIsSpringPlusDashpot) {
  Vec3 spring{1e-5, 0, 0};
  const Vec3 vt{0.01, 0, 0};
  const double dt = 1e-4, kt = 1e5, gt = 10.0;
  const Vec3 f = MindlinTangential::force(spring, vt, dt, kt, gt, 0.5, 100.0);
  EXPECT_DOUBLE_EQ(spring.x, 1e-5 + 1e-6);
  EXPECT_DOUBLE_EQ(f.x, -kt * spring.x - gt * vt.x);
}

TEST(MindlinTangential, SlidingIsCappedAtCoulomb) {
  Vec3 spring{1e-3, 1e-3, 0};
  const double kt = 1e5, mu = 0.3, fn = 50.0;
  const Vec3 v{0.1, 0, 0};
  const Vec3 f = MindlinTangential::force(spring, v, 1e-4, kt, 10.0, mu, fn);
  EXPECT_NEAR(norm(f), mu * fn, 1e-12);
  // The spring is cut back so that spring plus dashpot give exactly the capped force.
  const Vec3 again = -(spring * kt + v * 10.0);
  EXPECT_NEAR(norm(again - f), 0.0, 1e-9);
  EXPECT_LT(dot(f, spring), 0.0);
  // A fast slider with no spring yet still feels no more than Coulomb.
  Vec3 fresh{};
  EXPECT_NEAR(norm(MindlinTangential::force(fresh, {20.0, 0, 0}, 0.0, kt, 10.0, mu, fn)), mu * fn,
              1e-12);
  Vec3 s0{};
  EXPECT_EQ(norm(MindlinTangential::force(s0, {}, 1e-4, kt, 10.0, 0.0, fn)), 0.0);
}

TEST(ConstantTorqueRolling, OpposesRollingWithFixedMagnitude) {
  const Vec3 w{0, 0, 3.0};
  const Vec3 t = ConstantTorqueRolling::torque(w, 0.1, 0.02, 40.0);
  EXPECT_NEAR(t.z, -0.1 * 0.02 * 40.0, 1e-15);
  EXPECT_NEAR(norm(ConstantTorqueRolling::torque(w * 100.0, 0.1, 0.02, 40.0)), 0.08, 1e-15);
  EXPECT_EQ(norm(ConstantTorqueRolling::torque({}, 0.1, 0.02, 40.0)), 0.0);
}

TEST(EpsdRolling, SpringBuildsThenMobilises) {
  const double kn = 1e5, mu_r = 0.1, r = 0.02, fn = 10.0;
  const double kr = EpsdRolling::stiffness(kn, mu_r, r);
  EXPECT_DOUBLE_EQ(kr, 2.25 * kn * mu_r * mu_r * r * r);
  const double limit = mu_r * r * fn;
  Vec3 spring{};
  const Vec3 w{0, 0, 1.0};
  const double dt = 1e-4;
  Vec3 t = EpsdRolling::torque(spring, w, dt, kr, limit, 0.0, 1e-4);
  EXPECT_NEAR(t.z, -kr * dt, 1e-15);  // elastic: spring torque only (no damping here)
  for (int k = 0; k < 100000; ++k)
    t = EpsdRolling::torque(spring, w, dt, kr, limit, 0.3, 1e-4);
  EXPECT_NEAR(norm(t), limit, 1e-12);  // plastic: capped, no dashpot
  EXPECT_LT(t.z, 0.0);
}

TEST(EvaluateContact, FrictionlessElasticIsPureHertz) {
  PairCoefficients c;
  c.e_star = 1e8;
  c.g_star = 4e7;
  c.tangent_damp_ratio = std::sqrt(4 * c.g_star / c.e_star);
  ContactKinematics k;
  k.n = {0, 1, 0};
  k.overlap = 1e-4;
  k.v_rel = {1.0, -0.5, 0.0};
  k.r_eff = 0.02;
  k.m_eff = 0.1;
  double shear[3] = {0, 0, 0}, roll[3] = {0, 0, 0};
  const ContactForces f = evaluate_contact<RollingKind::none>(c, k, 1e-5, shear, roll);
  EXPECT_NEAR(f.force.y, 4.0 / 3.0 * c.e_star * std::sqrt(0.02 * 1e-4) * 1e-4, 1e-9);
  EXPECT_EQ(f.force.x, 0.0);
  EXPECT_EQ(shear[0], 0.0);
}

}  // namespace
