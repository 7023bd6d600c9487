// A sphere on a plane: sliding friction brings it to pure rolling at 5/7 of its initial
// speed; constant-torque rolling resistance then stops it at s = 7 v0² / (10 μ_r g).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "dem_test_setup.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;

constexpr double kG = sagmill::analytic::kStandardGravity;

// Sphere resting on the plane y = 0 at its static Hertz overlap, so it does not bounce.
struct OnPlane {
  std::unique_ptr<Simulation> sim;
  std::uint64_t id = 0;
  double radius = 0.0;
};

OnPlane on_plane(const Interaction& in, const std::string& rolling, const Vec3& v0,
                 const Vec3& w0) {
  const MaterialTable t = table1(in);
  SimulationSettings s;
  s.gravity = {0.0, -kG, 0.0};
  s.model.rolling = rolling;
  OnPlane out;
  out.radius = 0.0375;
  out.sim = std::make_unique<Simulation>(s, t);
  const double r = out.radius;
  const double m = t[kOre].density * 4.0 / 3.0 * M_PI * r * r * r;
  const double e_star = HertzNormal::effective_modulus(
      t[kOre].youngs_modulus(), t[kOre].poisson, t[kLiner].youngs_modulus(), t[kLiner].poisson);
  const double delta = std::pow(m * kG / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  out.id = out.sim->add_particle({{0, r - delta, 0}, v0, w0, r, kOre});
  out.sim->add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 1, 0}, kLiner));
  out.sim->initialize();
  return out;
}

TEST(SlidingSphere, ReachesPureRollingAtFiveSevenths) {
  for (const double mu : {0.2, 0.5}) {
    const double v0 = 2.0;
    OnPlane c = on_plane(pair(0.5, mu), "none", {v0, 0, 0}, {});
    const double t_slide = 2.0 * v0 / (7.0 * mu * kG);
    const auto steps = static_cast<std::uint64_t>(2.0 * t_slide / c.sim->time_step());
    c.sim->step(steps);
    const auto& p = c.sim->particles();
    const std::size_t i = c.sim->index_of(c.id);
    std::printf("[measured] 5/7 rule mu=%.1f: v/v0 = %.5f, error %+.3f %%\n", mu, p.vx[i] / v0,
                100.0 * (p.vx[i] / (5.0 / 7.0 * v0) - 1.0));
    EXPECT_NEAR(p.vx[i] / (5.0 / 7.0 * v0), 1.0, 0.01) << "mu=" << mu;
    // Rolling: contact point at rest, v = -ω_z R.
    EXPECT_NEAR(-p.wz[i] * c.radius / p.vx[i], 1.0, 0.01);
    // Distance slid while decelerating at μ g, then rolling at 5/7 v0.
    const double x_slide = v0 * t_slide - 0.5 * mu * kG * t_slide * t_slide;
    const double x_expected = x_slide + 5.0 / 7.0 * v0 * (c.sim->time() - t_slide);
    EXPECT_NEAR(p.x[i] / x_expected, 1.0, 0.01);
  }
}

TEST(RollingResistance, ConstantTorqueStopsWhereTheorySays) {
  const double v0 = 1.0, mu_r = 0.1;
  const double r = 0.0375;
  OnPlane c = on_plane(pair(0.5, 0.5, mu_r), "cdt", {v0, 0, 0}, {0, 0, -v0 / r});
  // m a (1 + I/(m R²)) = -μ_r R m g / R  =>  a = 5/7 μ_r g,  s = v0² / (2 a).
  const double s_theory = 7.0 * v0 * v0 / (10.0 * mu_r * kG);
  const std::size_t i = c.sim->index_of(c.id);
  double stop_x = -1.0;
  for (int k = 0; k < 200000 && stop_x < 0.0; ++k) {
    c.sim->step();
    if (c.sim->particles().vx[i] <= 0.0) stop_x = c.sim->particles().x[i];
  }
  ASSERT_GT(stop_x, 0.0) << "never stopped";
  std::printf("[measured] CDT stop: %.4f m, theory %.4f m, error %+.3f %%\n", stop_x, s_theory,
              100.0 * (stop_x / s_theory - 1.0));
  EXPECT_NEAR(stop_x / s_theory, 1.0, 0.01);
  // And it stays there (CDT chatters about zero spin, but does not creep).
  c.sim->step(static_cast<std::uint64_t>(0.5 / c.sim->time_step()));
  EXPECT_NEAR(c.sim->particles().x[i], stop_x, 1e-3);
}

TEST(RollingResistance, EpsdStopsARollingSphereAndHoldsIt) {
  const double v0 = 1.0, mu_r = 0.1, r = 0.0375;
  OnPlane c = on_plane(pair(0.5, 0.5, mu_r), "epsd", {v0, 0, 0}, {0, 0, -v0 / r});
  const double s_theory = 7.0 * v0 * v0 / (10.0 * mu_r * kG);
  c.sim->step(static_cast<std::uint64_t>(2.0 / c.sim->time_step()));
  const std::size_t i = c.sim->index_of(c.id);
  // Fully mobilised most of the way, so the distance is close to the CDT one.
  std::printf("[measured] EPSD stop: %.4f m (CDT theory %.4f m)\n", c.sim->particles().x[i],
              s_theory);
  EXPECT_NEAR(c.sim->particles().x[i] / s_theory, 1.0, 0.03);
  EXPECT_LT(std::fabs(c.sim->particles().vx[i]), 1e-3);
  EXPECT_LT(std::fabs(c.sim->particles().wz[i]), 1e-2);
}

}  // namespace
