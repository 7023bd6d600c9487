// Each physical sphere–mesh contact exactly once: flat regions made of many triangles act
// as one analytic plane (also exactly on shared edges and vertices, and while sliding
// across them), convex creases give one contact, concave creases two.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"

namespace sagmill::dem {
namespace {

std::vector<WallContact> contacts(const MeshFeatures& f, const Vec3& c, double r) {
  std::vector<std::uint32_t> all(f.mesh().num_triangles());
  std::iota(all.begin(), all.end(), 0u);
  std::vector<WallContact> out;
  sphere_mesh_contacts(f, all.data(), all.size(), c, r, out);
  return out;
}

// Hertz-like normal force k δ^{3/2} n summed over contacts (the force a wall law would give).
Vec3 normal_force(const std::vector<WallContact>& cs) {
  Vec3 f;
  for (const auto& c : cs)
    f += std::pow(c.overlap, 1.5) * c.normal;
  return f;
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

struct Plane {
  Vec3 n;
  Vec3 p;
  // The analytic sphere–plane contact.
  WallContact contact(const Vec3& c, double r) const {
    const double s = dot(c - p, n);
    WallContact w;
    w.overlap = r - s;
    w.normal = n;
    w.point = c - s * n;
    return w;
  }
};

void expect_same_as_plane(const std::vector<WallContact>& got, const Plane& plane, const Vec3& c,
                          double r, const std::string& where) {
  ASSERT_EQ(got.size(), 1u) << where;
  const WallContact want = plane.contact(c, r);
  EXPECT_LE(rel(got[0].overlap, want.overlap), 1e-9) << where;
  EXPECT_LE(norm(got[0].normal - want.normal), 1e-9) << where;
  EXPECT_LE(norm(got[0].point - want.point), 1e-9 * std::max(1.0, norm(want.point))) << where;
  const Vec3 f = normal_force(got), g = normal_force({want});
  EXPECT_LE(norm(f - g), 1e-9 * norm(g)) << where;
}

TEST(SphereMeshContact, SphereOnAGridOfManyTrianglesIsOneAnalyticPlane) {
  // A tilted, shifted 10 × 10 grid (200 irregular triangles).
  const tm::Rotation rot = tm::Rotation::about({0.3, -1.0, 0.4}, 0.9);
  const Vec3 shift{0.4, -1.1, 2.3};
  const TriangleMesh grid = tm::flat_grid(10, 1.0, 11, rot, shift);
  const MeshFeatures f(grid);
  ASSERT_EQ(f.num_patches(), 1u);
  const Plane plane{rot(Vec3{0, 0, 1}), shift};
  const double r = 0.05;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.8, 0.8), d(0.0, 0.9 * r);
  // Random positions.
  for (int k = 0; k < 400; ++k) {
    const Vec3 c = rot(Vec3{u(rng), u(rng), r - d(rng)}) + shift;
    expect_same_as_plane(contacts(f, c, r), plane, c, r, "random " + std::to_string(k));
  }
  // Exactly above every vertex and every edge midpoint (shared by 2…6 triangles).
  for (std::size_t v = 0; v < grid.num_vertices(); ++v) {
    const Vec3 local = grid.vertex(v) - shift;
    if (std::abs(dot(local, rot(Vec3{1, 0, 0}))) > 0.9 ||
        std::abs(dot(local, rot(Vec3{0, 1, 0}))) > 0.9)
      continue;  // keep the sphere off the rim
    const Vec3 c = grid.vertex(v) + (r - 0.01) * plane.n;
    expect_same_as_plane(contacts(f, c, r), plane, c, r, "vertex " + std::to_string(v));
  }
  for (const auto& e : grid.edges()) {
    const Vec3 m = 0.5 * (grid.vertex(e.v0) + grid.vertex(e.v1));
    const Vec3 local = m - shift;
    if (std::abs(dot(local, rot(Vec3{1, 0, 0}))) > 0.9 ||
        std::abs(dot(local, rot(Vec3{0, 1, 0}))) > 0.9)
      continue;
    const Vec3 c = m + (r - 0.002) * plane.n;
    expect_same_as_plane(contacts(f, c, r), plane, c, r, "edge midpoint");
  }
}

TEST(SphereMeshContact, SlidingAcrossEdgesAndVerticesKeepsOneContactAndOneFeature) {
  // An axis-aligned regular grid so that the path runs exactly along edges and through
  // vertices, then diagonally across many edges.
  const TriangleMesh grid = tm::flat_grid(8, 1.0, 2, tm::Rotation::about({0, 0, 1}, 0.0), {},
                                          /*jitter=*/0.0);
  const MeshFeatures f(grid);
  const Plane plane{{0, 0, 1}, {0, 0, 0}};
  const double r = 0.04;
  std::uint64_t feature = ~0ull;
  const int steps = 2000;
  for (int k = 0; k <= steps; ++k) {
    const double s = -0.7 + 1.4 * k / steps;
    for (const Vec3& c : {Vec3{s, 0.0, r - 1e-3}, Vec3{s, 0.25, r - 2e-3}, Vec3{s, s, r - 5e-4},
                          Vec3{s, 0.5 * s + 0.01, r - 3e-3}}) {
      const auto got = contacts(f, c, r);
      expect_same_as_plane(got, plane, c, r, "slide s=" + std::to_string(s));
      if (got.empty()) continue;
      if (feature == ~0ull) feature = got[0].feature;
      EXPECT_EQ(got[0].feature, feature);  // tangential history survives edge crossings
    }
  }
}

TEST(SphereMeshContact, FanAroundASharedVertexIsOnePlane) {
  const TriangleMesh fan = tm::flat_fan(12, 1.0);
  const MeshFeatures f(fan);
  const Plane plane{{0, 0, 1}, {0, 0, 0}};
  const double r = 0.1;
  for (const Vec3& c :
       {Vec3{0, 0, 0.05}, Vec3{1e-12, 0, 0.05}, Vec3{0.3, 0, 0.01}, Vec3{0.02, 0.02, 0.099}}) {
    expect_same_as_plane(contacts(f, c, r), plane, c, r, "fan");
  }
}

// Floor z = 0 for x ∈ [0, 1] (normal +z) and wall x = 0 for z ∈ [0, 1] (normal +x): the
// inside corner of a lifter foot on the shell.
TriangleMesh concave_corner(int n) {
  const TriangleMesh floor =
      tm::flat_grid(n, 0.5, 1, tm::Rotation::about({0, 0, 1}, 0.0), {0.5, 0.0, 0.0});
  // Wall: (x, y, z) → (z, y, 0.5 − x), a quarter turn about y taking +z to +x.
  const TriangleMesh wall = tm::mapped(
      tm::flat_grid(n, 0.5, 2, tm::Rotation::about({0, 0, 1}, 0.0), {}), [](const Vec3& p) {
        return Vec3{p.z, p.y, 0.5 - p.x};
      });
  return tm::merge(floor, wall);
}

TEST(SphereMeshContact, ConcaveCreaseGivesTwoContactsLikeTwoPlanes) {
  const TriangleMesh m = concave_corner(4);
  const MeshFeatures f(m);
  EXPECT_EQ(f.num_patches(), 2u);
  const Plane floor{{0, 0, 1}, {0, 0, 0}}, wall{{1, 0, 0}, {0, 0, 0}};
  ASSERT_LE(norm(m.normal(m.num_triangles() - 1) - wall.n), 1e-12);
  const double r = 0.05;
  for (const Vec3& c : {Vec3{0.04, 0.1, 0.045}, Vec3{0.049, -0.2, 0.01}, Vec3{0.03, 0.0, 0.03}}) {
    const auto got = contacts(f, c, r);
    ASSERT_EQ(got.size(), 2u);
    const WallContact a = floor.contact(c, r), b = wall.contact(c, r);
    // Sorted by feature: find which is which by normal.
    const WallContact& gf = got[0].normal.z > 0.5 ? got[0] : got[1];
    const WallContact& gw = got[0].normal.z > 0.5 ? got[1] : got[0];
    EXPECT_LE(rel(gf.overlap, a.overlap), 1e-9);
    EXPECT_LE(rel(gw.overlap, b.overlap), 1e-9);
    EXPECT_LE(norm(gf.normal - a.normal), 1e-12);
    EXPECT_LE(norm(gw.normal - b.normal), 1e-12);
    EXPECT_NE(gf.feature, gw.feature);
  }
  // Touching only the floor near the crease: one contact.
  const auto one = contacts(f, {0.2, 0.0, 0.04}, r);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].overlap, 0.01, 1e-15);
}

// A convex ridge: top face z = 0 for x ∈ [−1, 0] (normal +z) and side face x = 0 for
// z ∈ [−1, 0] (normal +x): the top corner of a lifter.
TriangleMesh convex_ridge(int n) {
  const TriangleMesh top =
      tm::flat_grid(n, 0.5, 4, tm::Rotation::about({0, 0, 1}, 0.0), {-0.5, 0.0, 0.0});
  const TriangleMesh side = tm::mapped(
      tm::flat_grid(n, 0.5, 5, tm::Rotation::about({0, 0, 1}, 0.0), {}), [](const Vec3& p) {
        return Vec3{p.z, p.y, -0.5 - p.x};
      });
  return tm::merge(top, side);
}

TEST(SphereMeshContact, ConvexEdgeGivesOneContactContinuousAcrossRegions) {
  const TriangleMesh m = convex_ridge(4);
  const MeshFeatures f(m);
  EXPECT_EQ(f.num_patches(), 2u);
  const double r = 0.05;
  // In the edge's Voronoi region (x > 0, z > 0): one contact at the crease line.
  const Vec3 c{0.02, 0.1, 0.03};
  const auto got = contacts(f, c, r);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(feature_kind(got[0].feature), FeatureKind::crease);
  EXPECT_NEAR(got[0].overlap, r - std::hypot(0.02, 0.03), 1e-15);
  EXPECT_LE(norm(got[0].point - Vec3{0, 0.1, 0}), 1e-15);
  // Exactly above a vertex on the crease line (shared by four triangles): one contact.
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    const Vec3 p = m.vertex(v);
    if (p.x != 0.0 || p.z != 0.0 || std::abs(p.y) > 0.4) continue;
    const auto at = contacts(f, p + Vec3{0.01, 0.0, 0.02}, r);
    ASSERT_EQ(at.size(), 1u);
    EXPECT_EQ(at[0].feature, got[0].feature);  // one crease id along the whole line
  }
  // Sweep the centre around the edge at constant distance 0.04: one contact throughout,
  // overlap constant, and the normal turns smoothly from +z (above the top) to +x.
  Vec3 last_n{0, 0, 1};
  for (int k = 0; k <= 400; ++k) {
    const double a = -0.3 + (3.14159265358979323846 / 2 + 0.6) * k / 400;  // angle from +z
    const double x = 0.04 * std::sin(a), z = 0.04 * std::cos(a);
    Vec3 c2{x, 0.05, z};
    // Over the faces the distance is to the plane: keep it at 0.04 there as well.
    if (a < 0.0) c2 = {x, 0.05, 0.04};
    if (a > 3.14159265358979323846 / 2) c2 = {0.04, 0.05, z};
    const auto cs = contacts(f, c2, r);
    ASSERT_EQ(cs.size(), 1u) << "k=" << k;
    EXPECT_NEAR(cs[0].overlap, 0.01, 1e-12) << "k=" << k;
    EXPECT_LE(norm(cs[0].normal - last_n), 0.02) << "k=" << k;  // no jump
    last_n = cs[0].normal;
  }
  EXPECT_LE(norm(last_n - Vec3{1, 0, 0}), 1e-12);
}

TEST(SphereMeshContact, BehindTheWallAndOutOfReachGiveNothing) {
  const TriangleMesh grid = tm::flat_grid(4, 1.0, 9, tm::Rotation::about({0, 0, 1}, 0.0), {}, 0.0);
  const MeshFeatures f(grid);
  EXPECT_TRUE(contacts(f, {0.1, 0.1, 0.2}, 0.1).empty());  // gap
  EXPECT_TRUE(contacts(f, {0.1, 0.1, 0.1}, 0.1).empty());  // just touching, δ = 0
  const auto rim = contacts(f, {1.2, 0.25, 0.1}, 0.5);     // past the rim: its edge
  ASSERT_EQ(rim.size(), 1u);
  EXPECT_EQ(feature_kind(rim[0].feature), FeatureKind::crease);
  EXPECT_NEAR(rim[0].overlap, 0.5 - std::hypot(0.2, 0.1), 1e-15);
  // Centre slightly behind the plane (deep overlap): still the plane's contact, δ > r.
  const auto deep = contacts(f, {0.1, 0.1, -0.01}, 0.1);
  ASSERT_EQ(deep.size(), 1u);
  EXPECT_NEAR(deep[0].overlap, 0.11, 1e-15);
  EXPECT_EQ(deep[0].normal, (Vec3{0, 0, 1}));
}

TEST(SphereMeshContact, DuplicateCandidatesDoNotDuplicateContacts) {
  const TriangleMesh grid = tm::flat_grid(3, 1.0, 9, tm::Rotation::about({0, 0, 1}, 0.0), {});
  const MeshFeatures f(grid);
  std::vector<std::uint32_t> ids;
  for (int rep = 0; rep < 3; ++rep) {
    for (std::uint32_t t = 0; t < grid.num_triangles(); ++t)
      ids.push_back(t);
  }
  std::vector<WallContact> out;
  sphere_mesh_contacts(f, ids.data(), ids.size(), {0.0, 0.0, 0.09}, 0.1, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].overlap, 0.01, 1e-15);
}

}  // namespace
}  // namespace sagmill::dem

namespace sagmill::dem {
namespace {

TEST(SphereMeshContact, RollingAlongAFacetedShellIsOneSmoothContact) {
  // A plain Φ6 m shell of 240 facets (1.5° creases): a sphere running round at constant
  // distance from the axis has one contact with one feature id, its overlap within the
  // polygon's sagitta of the cylinder's, its normal within half a facet angle of radial,
  // and no jumps at the creases.
  DrumParameters p;
  p.lifters.count = 0;
  p.axial_segments = 4;
  const TriangleMesh shell = generate_drum_mesh(p);
  const MeshFeatures smooth(shell);
  const MeshFeatures sharp(shell, 1e-6, 0.0);  // no smoothing, for comparison
  const double R = 3.0, r = 0.0375, delta = 5e-5;
  const double seg = 2 * 3.14159265358979323846 / p.shell_segments;
  const double sagitta = R * (1 - std::cos(seg / 2));
  const double rho = R - r + delta;
  std::uint64_t feature = ~0ull;
  double last_overlap = -1.0;
  int doubles_without_smoothing = 0;
  const int steps = 4000;
  for (int k = 0; k <= steps; ++k) {
    const double a = 0.3 + 6 * seg * k / steps;  // across six facets and six creases
    const Vec3 c{rho * std::cos(a), rho * std::sin(a), 2.0};
    const auto got = contacts(smooth, c, r);
    ASSERT_EQ(got.size(), 1u) << "k=" << k;
    if (feature == ~0ull) feature = got[0].feature;
    EXPECT_EQ(got[0].feature, feature);
    EXPECT_GE(got[0].overlap, delta - 1e-12);
    EXPECT_LE(got[0].overlap, delta + sagitta + 1e-12);
    const Vec3 radial{-std::cos(a), -std::sin(a), 0.0};
    EXPECT_LE(std::acos(std::min(1.0, dot(got[0].normal, radial))), seg / 2 + 1e-9);
    if (last_overlap >= 0) {
      EXPECT_LE(std::abs(got[0].overlap - last_overlap), 2e-6) << "jump at k=" << k;
    }
    last_overlap = got[0].overlap;  // slope ≤ sin(seg/2) × 0.12 mm per step
    doubles_without_smoothing += contacts(sharp, c, r).size() == 2 ? 1 : 0;
  }
  // Without smoothing a sphere at a crease touches both facets (two contacts, twice the
  // force there): the double-force artefact the smooth groups remove.
  EXPECT_GT(doubles_without_smoothing, 0);
  RecordProperty("double_contacts_without_smoothing", doubles_without_smoothing);
}

TEST(MeshFeatures, DrumShellArcsAreSmoothGroupsLiftersAndEndsAreSharp) {
  const TriangleMesh m = generate_drum_mesh(DrumParameters{});
  const MeshFeatures f(m);
  // 24 shell arcs + 24 × (top + 2 sides) + 2 end walls.
  EXPECT_EQ(f.num_groups(), 24u + 72u + 2u);
}

}  // namespace
}  // namespace sagmill::dem

namespace sagmill::dem {
namespace {

TEST(SphereMeshContact, InTheDrumTheDeepestPointIsAlwaysReportedAndNoFeatureTwice) {
  // Random spheres around the lifters, the shell and the end walls of the default drum:
  // the deepest contact equals r minus the exact distance to the mesh (no contact missed),
  // no contact is deeper, features are distinct and normals point to the centre.
  const TriangleMesh m = generate_drum_mesh(DrumParameters{});
  const MeshFeatures f(m);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = 0.0375;
  int touching = 0, multiple = 0;
  for (int k = 0; k < 3000; ++k) {
    const double a = 2 * 3.14159265358979323846 * u(rng);
    const double rho = 2.80 + 0.21 * u(rng);
    const double z = k % 3 == 0 ? 0.05 * u(rng) : 4.0 * u(rng);
    const Vec3 c{rho * std::cos(a), rho * std::sin(a), z};
    double dmin = 1e300;
    for (std::size_t t = 0; t < m.num_triangles(); ++t) {
      const auto q = m.corners(t);
      dmin = std::min(dmin, norm(c - closest_point_on_triangle(c, q[0], q[1], q[2]).point));
    }
    // Only spheres whose centre is inside the drum interior (not in a lifter or the wall).
    bool inside = z > 0.0 && z < 4.0 && rho < 3.0 * std::cos(3.14159265358979323846 / 240);
    for (int j = 0; j < 24 && inside; ++j) {
      const double phi = 2 * 3.14159265358979323846 * j / 24;
      const double along = rho * std::cos(a - phi), across = rho * std::sin(a - phi);
      if (along > 2.85 && std::abs(across) < 0.075 + (along - 2.85) * std::tan(0.349066)) {
        inside = false;
      }
    }
    if (!inside) continue;
    const auto cs = contacts(f, c, r);
    if (dmin >= r) {
      EXPECT_TRUE(cs.empty()) << k;
      continue;
    }
    ++touching;
    multiple += cs.size() > 1 ? 1 : 0;
    ASSERT_FALSE(cs.empty()) << "missed contact at k=" << k;
    double deepest = 0.0;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      deepest = std::max(deepest, cs[i].overlap);
      EXPECT_LE(cs[i].overlap, r - dmin + 1e-12);
      EXPECT_NEAR(norm(cs[i].normal), 1.0, 1e-12);
      EXPECT_GT(dot(c - cs[i].point, cs[i].normal), 0.0);
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_NE(cs[i].feature, cs[j].feature);
    }
    EXPECT_NEAR(deepest, r - dmin, 1e-12) << k;
  }
  EXPECT_GT(touching, 300);
  EXPECT_GT(multiple, 5);  // lifter feet and end-wall creases: two real contacts
  RecordProperty("touching", touching);
  RecordProperty("multiple", multiple);
}

}  // namespace
}  // namespace sagmill::dem
