// MeshDrumWall: the engine's Wall for the rotating drum mesh — world-frame contacts with
// wall velocity ω ẑ × r, a candidate cache that stays right while the drum turns, and
// concurrent find_contacts equal to serial.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <memory>
#include <numeric>
#include <random>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"

namespace sagmill::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Reference: all triangles, in the drum frame, transformed by hand.
std::vector<WallContact> reference(const MeshDrumWall& w, const Vec3& c, double r) {
  std::vector<std::uint32_t> all(w.mesh().num_triangles());
  std::iota(all.begin(), all.end(), 0u);
  std::vector<WallContact> out;
  sphere_mesh_contacts(w.features(), all.data(), all.size(), w.motion().to_drum(c), r, out);
  for (auto& k : out) {
    k.point = w.motion().to_world(k.point);
    k.normal = w.motion().to_world(k.normal);
    k.wall_velocity = w.motion().wall_velocity(k.point);
  }
  return out;
}

void expect_equal(const std::vector<WallContact>& a, const std::vector<WallContact>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].feature, b[k].feature);
    EXPECT_EQ(a[k].overlap, b[k].overlap);
    EXPECT_EQ(a[k].point, b[k].point);
    EXPECT_EQ(a[k].normal, b[k].normal);
    EXPECT_EQ(a[k].wall_velocity, b[k].wall_velocity);
  }
}

// Spheres near the shell of the default drum, some touching it.
struct Charge {
  std::vector<double> x, y, z, r;
};
Charge near_shell(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Charge c;
  for (int i = 0; i < n; ++i) {
    const double rad = 0.0375;
    const double rho = 3.0 - 0.16 - 0.3 * u(rng);  // around the lifter tops and below
    const double a = 2 * kPi * u(rng);
    c.x.push_back(rho * std::cos(a));
    c.y.push_back(rho * std::sin(a));
    c.z.push_back(0.02 + 3.96 * u(rng));
    c.r.push_back(rad);
  }
  return c;
}

TEST(MeshDrumWall, RestingOnTheShellGivesTheShellContactAndWallVelocity) {
  DrumParameters p;
  p.lifters.count = 0;  // plain shell: every facet a plane at distance R cos(π/S)
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(1.5));
  MeshDrumWall w(generate_drum_mesh(p), motion, 3);
  EXPECT_EQ(w.material(), 3);
  motion->advance_to(0.4);  // θ = 0.6 rad
  // The facet between shell vertices k and k+1 has its mid-normal at drum angle (k+½)·seg.
  const double seg = 2 * kPi / p.shell_segments;
  const double a_drum = 10.5 * seg;
  const double apothem = 3.0 * std::cos(seg / 2);
  const double r = 0.05, overlap = 1e-3;
  const Vec3 c_drum{(apothem - r + overlap) * std::cos(a_drum),
                    (apothem - r + overlap) * std::sin(a_drum), 2.0};
  const Vec3 c = w.motion().to_world(c_drum);
  std::vector<WallContact> out;
  w.find_contacts(0, c, r, out);  // no rebuild yet: a direct query
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].overlap, overlap, 1e-12);
  // Normal towards the axis, at world angle a_drum + θ.
  const double a_world = a_drum + 0.6;
  EXPECT_NEAR(out[0].normal.x, -std::cos(a_world), 1e-12);
  EXPECT_NEAR(out[0].normal.y, -std::sin(a_world), 1e-12);
  EXPECT_NEAR(std::hypot(out[0].point.x, out[0].point.y), apothem, 1e-12);
  const Vec3& q = out[0].point;
  EXPECT_EQ(out[0].wall_velocity, (Vec3{-1.5 * q.y, 1.5 * q.x, 0.0}));
  EXPECT_NEAR(norm(out[0].wall_velocity), 1.5 * apothem, 1e-12);
  EXPECT_EQ(out[0].wall_angular_velocity, (Vec3{0.0, 0.0, 1.5}));  // for rolling resistance
  EXPECT_EQ(w.stale_queries(), 1u);
}

TEST(MeshDrumWall, CacheStaysExactWhileTheDrumTurnsAndFallsBackWhenItTurnsTooFar) {
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(1.6));
  MeshDrumWall w(generate_drum_mesh(DrumParameters{}), motion, 0);
  const Charge ch = near_shell(1500, 4);
  const std::size_t n = ch.x.size();
  const double skin = 0.01;
  motion->advance_to(0.0);
  w.rebuild(n, ch.x.data(), ch.y.data(), ch.z.data(), ch.r.data(), skin);
  std::size_t touching = 0;
  std::vector<WallContact> got;
  // Turn the drum in small steps: at the shell 1.6 rad/s × 3 m = 4.8 m/s, so 1 ms turns it
  // by 4.8 mm (< skin/2 + allowance = 15 mm): the cache must serve every query.
  for (double t : {0.0005, 0.001, 0.002}) {
    motion->advance_to(t);
    for (std::size_t i = 0; i < n; ++i) {
      got.clear();
      const Vec3 c{ch.x[i], ch.y[i], ch.z[i]};
      w.find_contacts(i, c, ch.r[i], got);
      expect_equal(got, reference(w, c, ch.r[i]));
      touching += got.empty() ? 0 : 1;
    }
  }
  EXPECT_EQ(w.stale_queries(), 0u);
  EXPECT_FALSE(w.needs_rebuild());
  EXPECT_GT(touching, 50u);
  // Turn it by 0.1 rad (30 cm at the shell): the cache is stale, answers stay exact.
  motion->advance_to(0.1 / 1.6);
  EXPECT_TRUE(w.needs_rebuild());
  for (std::size_t i = 0; i < n; ++i) {
    got.clear();
    const Vec3 c{ch.x[i], ch.y[i], ch.z[i]};
    w.find_contacts(i, c, ch.r[i], got);
    expect_equal(got, reference(w, c, ch.r[i]));
  }
  EXPECT_GT(w.stale_queries(), n / 2);
  // A rebuild makes the cache valid again.
  w.rebuild(n, ch.x.data(), ch.y.data(), ch.z.data(), ch.r.data(), skin);
  EXPECT_EQ(w.stale_queries(), 0u);
  EXPECT_FALSE(w.needs_rebuild());
}

// The engine skips find_contacts for spheres mark_reachable leaves unmarked. That is only
// right if none of them can touch the mesh before the next rebuild: move every sphere by
// up to skin/2 and turn the drum as far as needs_rebuild() allows; no unmarked sphere may
// touch any triangle (checked against all triangles), and the marked ones are exactly
// those whose cache holds a triangle.
TEST(MeshDrumWall, UnmarkedSpheresCannotTouchTheMeshBeforeTheNextRebuild) {
  const double omega = 1.6;
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(omega));
  MeshDrumWall w(generate_drum_mesh(DrumParameters{}), motion, 0);
  Charge ch = near_shell(1500, 9);
  // Some spheres well inside the charge too (nothing within reach).
  for (int k = 0; k < 300; ++k) {
    ch.x.push_back(0.01 * k - 1.5);
    ch.y.push_back(-1.0);
    ch.z.push_back(2.0);
    ch.r.push_back(0.0375);
  }
  const std::size_t n = ch.x.size();
  const double skin = 0.02;
  motion->advance_to(0.0);
  w.rebuild(n, ch.x.data(), ch.y.data(), ch.z.data(), ch.r.data(), skin);
  std::vector<std::uint8_t> reach(n, 0);
  w.mark_reachable(n, ch.x.data(), ch.y.data(), ch.z.data(), ch.r.data(), skin, reach.data());
  std::size_t unmarked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(reach[i] != 0, !w.cached_candidates(i).empty()) << "sphere " << i;
    unmarked += reach[i] == 0 ? 1 : 0;
  }
  ASSERT_GT(unmarked, 300u);
  ASSERT_LT(unmarked, n);
  // The furthest the drum may turn before needs_rebuild(): find it in small steps.
  double t = 0.0;
  while (!w.needs_rebuild() && t < 1.0) {
    t += 1e-4;
    motion->advance_to(t);
  }
  ASSERT_GT(t, 1e-3);
  motion->advance_to(t - 1e-4);  // the last pose before the rebuild is due
  ASSERT_FALSE(w.needs_rebuild());
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (reach[i] != 0) continue;
    for (int trial = 0; trial < 4; ++trial) {
      // Moved by skin/2 in a random direction (the engine's largest move between builds).
      Vec3 d{g(rng), g(rng), g(rng)};
      d = d * (0.5 * skin / norm(d));
      const Vec3 c{ch.x[i] + d.x, ch.y[i] + d.y, ch.z[i] + d.z};
      EXPECT_TRUE(reference(w, c, ch.r[i]).empty()) << "unmarked sphere " << i << " touches";
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
}

TEST(MeshDrumWall, ConcurrentFindContactsEqualsSerial) {
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(1.5));
  MeshDrumWall w(generate_drum_mesh(DrumParameters{}), motion, 0);
  const Charge ch = near_shell(3000, 9);
  const std::size_t n = ch.x.size();
  motion->advance_to(0.01);
  w.rebuild(n, ch.x.data(), ch.y.data(), ch.z.data(), ch.r.data(), 0.01);
  motion->advance_to(0.012);
  std::vector<std::vector<WallContact>> serial(n), parallel(n);
  for (std::size_t i = 0; i < n; ++i)
    w.find_contacts(i, {ch.x[i], ch.y[i], ch.z[i]}, ch.r[i], serial[i]);
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for num_threads(4) schedule(dynamic, 16)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    w.find_contacts(i, {ch.x[i], ch.y[i], ch.z[i]}, ch.r[i], parallel[i]);
  }
  for (std::size_t i = 0; i < n; ++i)
    expect_equal(parallel[i], serial[i]);
}

TEST(MeshDrumWall, LifterCornerAndFootContacts) {
  // Lifter 0 is centred on the drum's +x axis: top face at x = R − h = 2.85.
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(0.0));
  MeshDrumWall w(generate_drum_mesh(DrumParameters{}), motion, 0);
  std::vector<WallContact> out;
  const double r = 0.05;
  // On the top face centre: one contact, normal −x.
  w.find_contacts(0, {2.85 - r + 0.002, 0.0, 1.0}, r, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].overlap, 0.002, 1e-12);
  EXPECT_NEAR(out[0].normal.x, -1.0, 1e-12);
  // Beyond the top corner (0.075 off the centre line), in the corner's Voronoi region: one
  // crease contact at the corner line.
  out.clear();
  w.find_contacts(0, {2.85 - 0.02, 0.075 + 0.02, 1.0}, r, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(feature_kind(out[0].feature), FeatureKind::crease);
  EXPECT_NEAR(out[0].overlap, r - std::hypot(0.02, 0.02), 1e-12);
  // In the lifter foot (side face meets the shell): two contacts (concave crease).
  const LifterShape s = lifter_shape(DrumParameters{});
  const double fa = s.foot_half_angle_rad;
  const Vec3 foot{3.0 * std::cos(fa), 3.0 * std::sin(fa), 2.0};
  const double alpha = 20 * kPi / 180;
  const Vec3 n_side{-std::sin(alpha), std::cos(alpha), 0.0};
  const Vec3 n_shell{-std::cos(fa + 0.01), -std::sin(fa + 0.01), 0.0};
  const Vec3 into = (n_side + n_shell) / norm(n_side + n_shell);  // bisector of the wedge
  out.clear();
  w.find_contacts(0, foot + (r - 0.003) * into, r, out);
  EXPECT_EQ(out.size(), 2u);
}

}  // namespace
}  // namespace sagmill::dem
