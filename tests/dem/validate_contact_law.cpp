// Two-body contacts against Hertz theory and the restitution the damping is built for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "dem_test_setup.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"

namespace {

using namespace sagmill::dem;
using namespace sagmill::dem::test;

struct Body {
  double radius;
  int material;
};

double effective_modulus(const MaterialTable& t, int a, int b) {
  return HertzNormal::effective_modulus(t[a].youngs_modulus(), t[a].poisson, t[b].youngs_modulus(),
                                        t[b].poisson);
}

double mass_of(const MaterialTable& t, const Body& b) {
  return t[b.material].density * 4.0 / 3.0 * M_PI * std::pow(b.radius, 3);
}

// Hertz elastic impact: δ_max = (15 m* v² / (16 E* √R*))^{2/5} and
// t_c = 2 δ_max/v ∫₀¹ dx / √(1 - x^{5/2}) = (4/5) B(2/5, 1/2) δ_max / v (≈ 2.94 δ_max/v).
double hertz_contact_time(double m_eff, double r_eff, double e_star, double v) {
  const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return 0.8 * beta * dmax / v;
}

struct Impact {
  double duration = 0.0;
  double restitution = 0.0;
};

// Head-on impact at relative speed v along x; a null `b` means a liner plane at x = 0.
Impact impact(const Body& a, const Body* b, double e, double v, double dt_fraction_of_tc) {
  const MaterialTable t = table1(pair(e, 0.0));
  double m_eff, r_eff, e_star;
  if (b) {
    const double ma = mass_of(t, a), mb = mass_of(t, *b);
    m_eff = ma * mb / (ma + mb);
    r_eff = a.radius * b->radius / (a.radius + b->radius);
    e_star = effective_modulus(t, a.material, b->material);
  } else {
    m_eff = mass_of(t, a);
    r_eff = a.radius;
    e_star = effective_modulus(t, a.material, kLiner);
  }
  const double tc = hertz_contact_time(m_eff, r_eff, e_star, v);
  SimulationSettings s = no_gravity();
  s.time_step = dt_fraction_of_tc * tc;
  Simulation sim(s, t);
  const double initial_gap = 1e-4;
  std::uint64_t ia, ib = 0;
  if (b) {
    ia = sim.add_particle(
        {{-a.radius - initial_gap, 0, 0}, {0.5 * v, 0, 0}, {}, a.radius, a.material});
    ib = sim.add_particle(
        {{b->radius + initial_gap, 0, 0}, {-0.5 * v, 0, 0}, {}, b->radius, b->material});
  } else {
    ia = sim.add_particle({{a.radius + initial_gap, 0, 0}, {-v, 0, 0}, {}, a.radius, a.material});
    sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{1, 0, 0}, kLiner));
  }
  sim.initialize();
  auto relative_velocity = [&] {
    const auto& p = sim.particles();
    const double va = p.vx[sim.index_of(ia)];
    return b ? va - p.vx[sim.index_of(ib)] : va;
  };
  const double v0 = relative_velocity();
  // Surface gap; contact start and end are located by linear interpolation of its zero
  // crossings between steps, so the duration is resolved far below one step.
  auto gap = [&] {
    const auto& p = sim.particles();
    const double xa = p.x[sim.index_of(ia)];
    return b ? p.x[sim.index_of(ib)] - xa - a.radius - b->radius : xa - a.radius;
  };
  double g_prev = gap(), t_start = -1.0, t_end = -1.0;
  for (int k = 0; k < 1000000 && t_end < 0.0; ++k) {
    const double t_prev = sim.time();
    sim.step();
    const double g = gap();
    const double crossing = t_prev + sim.time_step() * g_prev / (g_prev - g);
    if (g_prev > 0.0 && g <= 0.0) t_start = crossing;
    if (g_prev <= 0.0 && g > 0.0) t_end = crossing;
    g_prev = g;
  }
  sim.step(2);  // the last contact force is applied in the half kick after separation
  EXPECT_EQ(sim.contact_count(), 0u);
  return {t_end - t_start, -relative_velocity() / v0};
}

TEST(HertzImpact, ContactDurationWithinOnePercentOfTheory) {
  const Body ore{0.0375, kOre}, small_ore{0.025, kOre}, steel{0.05, kSteel};
  const MaterialTable t = table1(pair(1.0, 0.0));
  struct Case {
    Body a;
    Body b;
    double v;
  };
  for (const Case& c : {Case{ore, ore, 1.0}, Case{ore, small_ore, 3.0}, Case{ore, steel, 2.0},
                        Case{steel, steel, 1.0}}) {
    const double ma = mass_of(t, c.a), mb = mass_of(t, c.b);
    const double tc =
        hertz_contact_time(ma * mb / (ma + mb), c.a.radius * c.b.radius / (c.a.radius + c.b.radius),
                           effective_modulus(t, c.a.material, c.b.material), c.v);
    const Impact r = impact(c.a, &c.b, 1.0, c.v, 2e-3);
    std::printf(
        "[measured] contact duration %d-%d v=%.1f: %.4f ms, theory %.4f ms, error %+.4f %%\n",
        c.a.material, c.b.material, c.v, 1e3 * r.duration, 1e3 * tc,
        100.0 * (r.duration / tc - 1.0));
    EXPECT_NEAR(r.duration / tc, 1.0, 0.01) << "materials " << c.a.material << "-" << c.b.material;
    EXPECT_NEAR(r.restitution, 1.0, 1e-3);
    // The classic textbook constant 2.87 (m*²/(R* E*² v))^{1/5} is the same law.
    const double textbook =
        2.87 * std::pow(std::pow(ma * mb / (ma + mb), 2) /
                            (c.a.radius * c.b.radius / (c.a.radius + c.b.radius) *
                             std::pow(effective_modulus(t, c.a.material, c.b.material), 2) * c.v),
                        0.2);
    EXPECT_NEAR(r.duration / textbook, 1.0, 0.01);
  }
}

TEST(HertzImpact, SphereWallContactDurationWithinOnePercent) {
  const MaterialTable t = table1(pair(1.0, 0.0));
  const Body ore{0.0375, kOre};
  const double tc =
      hertz_contact_time(mass_of(t, ore), ore.radius, effective_modulus(t, kOre, kLiner), 2.0);
  const Impact r = impact(ore, nullptr, 1.0, 2.0, 2e-3);
  std::printf("[measured] contact duration ore-wall: error %+.4f %%\n",
              100.0 * (r.duration / tc - 1.0));
  EXPECT_NEAR(r.duration / tc, 1.0, 0.01);
}

TEST(Restitution, RecoveredWithinOnePercentSphereSphere) {
  const Body ore{0.0375, kOre}, steel{0.05, kSteel}, small_ore{0.03, kOre};
  for (const double e : {0.1, 0.5, 0.9}) {
    for (const double v : {0.5, 4.0}) {
      const Impact oo = impact(ore, &small_ore, e, v, 2e-3);
      const Impact os0 = impact(ore, &steel, e, v, 2e-3);
      const Impact ss0 = impact(steel, &steel, e, v, 2e-3);
      std::printf(
          "[measured] restitution e=%.1f v=%.1f: ore-ore %+.3f %%, ore-steel %+.3f %%, "
          "steel-steel %+.3f %%\n",
          e, v, 100.0 * (oo.restitution / e - 1.0), 100.0 * (os0.restitution / e - 1.0),
          100.0 * (ss0.restitution / e - 1.0));
      EXPECT_NEAR(oo.restitution / e, 1.0, 0.01) << "ore-ore e=" << e << " v=" << v;
      const Impact os = impact(ore, &steel, e, v, 2e-3);
      EXPECT_NEAR(os.restitution / e, 1.0, 0.01) << "ore-steel e=" << e << " v=" << v;
      const Impact ss = impact(steel, &steel, e, v, 2e-3);
      EXPECT_NEAR(ss.restitution / e, 1.0, 0.01) << "steel-steel e=" << e << " v=" << v;
    }
  }
}

TEST(Restitution, RecoveredWithinOnePercentSphereWall) {
  for (const double e : {0.1, 0.5, 0.9}) {
    for (const Body b : {Body{0.0375, kOre}, Body{0.05, kSteel}}) {
      const Impact r = impact(b, nullptr, e, 2.0, 2e-3);
      std::printf("[measured] restitution wall material %d e=%.1f: %+.3f %%\n", b.material, e,
                  100.0 * (r.restitution / e - 1.0));
      EXPECT_NEAR(r.restitution / e, 1.0, 0.01) << "material " << b.material << " e=" << e;
    }
  }
}

// At the default step (20 % of the Rayleigh time) the contact spans ~12 steps and
// restitution is recovered within a few percent (measured: 2.3 % low at 2 m/s).
TEST(Restitution, HoldsAtTheDefaultTimeStep) {
  const MaterialTable t = table1(pair(0.5, 0.0));
  Simulation sim(no_gravity(), t);
  const double r = 0.0375;
  const auto a = sim.add_particle({{-r - 1e-4, 0, 0}, {1.0, 0, 0}, {}, r, kOre});
  const auto b = sim.add_particle({{r + 1e-4, 0, 0}, {-1.0, 0, 0}, {}, r, kOre});
  sim.initialize();
  EXPECT_NEAR(sim.time_step() / sim.rayleigh_time(), 0.2, 1e-12);
  sim.step(400);
  ASSERT_EQ(sim.contact_count(), 0u);
  const auto& p = sim.particles();
  const double e = (p.vx[sim.index_of(b)] - p.vx[sim.index_of(a)]) / 2.0;
  std::printf("[measured] restitution at the default step: %.4f for e = 0.5\n", e);
  EXPECT_NEAR(e, 0.5, 0.015);
}

}  // namespace
