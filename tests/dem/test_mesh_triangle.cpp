// TriangleMesh adjacency and closedness; Ericson's closest point with its feature
// classification checked against brute-force sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"
#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

TEST(TriangleMesh, TetrahedronAdjacencyVolumeAndOrientation) {
  const TriangleMesh m = tm::tetrahedron();
  EXPECT_EQ(m.num_vertices(), 4u);
  EXPECT_EQ(m.num_triangles(), 4u);
  EXPECT_EQ(m.num_edges(), 6u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  EXPECT_EQ(m.boundary_edge_count(), 0u);
  // Inward normals: the divergence theorem gives minus the volume 1/6.
  EXPECT_NEAR(m.signed_volume(), -1.0 / 6.0, 1e-15);
  EXPECT_NEAR(flipped(m).signed_volume(), 1.0 / 6.0, 1e-15);
  for (std::size_t e = 0; e < m.num_edges(); ++e)
    EXPECT_EQ(m.edge_triangles(e).size(), 2u);
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    EXPECT_EQ(m.vertex_triangles(v).size(), 3u);
  // Each triangle's edge k joins its corners k and k+1.
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto& e = m.edges()[m.triangle_edges(t)[k]];
      const auto a = m.triangle(t)[k], b = m.triangle(t)[(k + 1) % 3];
      EXPECT_EQ(std::min(a, b), e.v0);
      EXPECT_EQ(std::max(a, b), e.v1);
    }
  }
  EXPECT_EQ(m.bounds().min, (Vec3{0, 0, 0}));
  EXPECT_EQ(m.bounds().max, (Vec3{1, 1, 1}));
  // Interior normals point towards the centroid.
  const Vec3 g{0.25, 0.25, 0.25};
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    EXPECT_GT(dot(m.normal(t), g - m.corners(t)[0]), 0.0);
  }
}

TEST(TriangleMesh, OpenAndMisorientedMeshesAreDetected) {
  const TriangleMesh m = tm::tetrahedron();
  std::vector<TriangleMesh::Triangle> t = m.triangles();
  t.pop_back();
  const TriangleMesh open(m.vertices(), t);
  EXPECT_FALSE(open.is_closed());
  EXPECT_EQ(open.boundary_edge_count(), 3u);
  t = m.triangles();
  std::swap(t[0][1], t[0][2]);
  const TriangleMesh flippedone(m.vertices(), t);
  EXPECT_TRUE(flippedone.is_closed());
  EXPECT_FALSE(flippedone.is_consistently_oriented());
}

TEST(TriangleMesh, IndexOutOfRangeIsAnInputError) {
  EXPECT_THROW(TriangleMesh({{0, 0, 0}, {1, 0, 0}}, {{0, 1, 2}}, "x.obj"), InputError);
}

// Brute force: the closest of a fine barycentric sampling of the triangle.
double sampled_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int n) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      const double u = double(i) / n, v = double(j) / n;
      best = std::min(best, norm(p - (a + u * (b - a) + v * (c - a))));
    }
  }
  return best;
}

TEST(ClosestPoint, MatchesBruteForceSamplingAndClassifiesTheRegion) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int seen[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int trial = 0; trial < 600; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    if (norm(cross(b - a, c - a)) < 0.05) continue;
    const Vec3 p{1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)};
    const ClosestPoint cp = closest_point_on_triangle(p, a, b, c);
    const double d = norm(p - cp.point);
    const int n = 120;
    const double sampled = sampled_distance(p, a, b, c, n);
    const double h = std::max({norm(b - a), norm(c - a), norm(c - b)}) / n;
    EXPECT_LE(d, sampled + 1e-12);    // nothing sampled is closer
    EXPECT_GE(d, sampled - 1.5 * h);  // and the sampling gets close to it
    ++seen[static_cast<int>(cp.region)];
    const Vec3 n_t = cross(b - a, c - a) / norm(cross(b - a, c - a));
    const Vec3 r = p - cp.point;
    switch (cp.region) {
      case TriangleRegion::face:  // p − q along the normal
        EXPECT_NEAR(norm(r - dot(r, n_t) * n_t), 0.0, 1e-12);
        break;
      case TriangleRegion::edge0:
      case TriangleRegion::edge1:
      case TriangleRegion::edge2: {
        const int k = static_cast<int>(cp.region) - 1;
        const Vec3 corner[3] = {a, b, c};
        const Vec3 e = corner[(k + 1) % 3] - corner[k];
        EXPECT_NEAR(dot(r, e), 0.0, 1e-12);                             // perpendicular to the edge
        EXPECT_NEAR(norm(cross(cp.point - corner[k], e)), 0.0, 1e-12);  // on its line
        break;
      }
      default: {
        const int k = static_cast<int>(cp.region) - 4;
        const Vec3 corner[3] = {a, b, c};
        EXPECT_EQ(cp.point, corner[k]);
      }
    }
  }
  for (int r = 0; r < 7; ++r)
    EXPECT_GT(seen[r], 5) << "region " << r << " never hit";
}

TEST(ClosestPoint, ExactlyOnEdgesAndVertices) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(closest_point_on_triangle({0.5, 0, 1}, a, b, c).region, TriangleRegion::edge0);
  EXPECT_EQ(closest_point_on_triangle({0.5, 0.5, 1}, a, b, c).region, TriangleRegion::edge1);
  EXPECT_EQ(closest_point_on_triangle({0, 0.5, 1}, a, b, c).region, TriangleRegion::edge2);
  EXPECT_EQ(closest_point_on_triangle({0, 0, 1}, a, b, c).region, TriangleRegion::vertex0);
  EXPECT_EQ(closest_point_on_triangle({1, 0, 1}, a, b, c).region, TriangleRegion::vertex1);
  EXPECT_EQ(closest_point_on_triangle({0, 1, 1}, a, b, c).region, TriangleRegion::vertex2);
  EXPECT_EQ(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c).region, TriangleRegion::face);
  EXPECT_LE(norm(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c).point - Vec3{0.2, 0.2, 0}),
            1e-16);
}

TEST(MeshFeatures, FlatGridIsOnePatchAndCubeHasCreasesAndCorners) {
  const TriangleMesh grid = tm::flat_grid(6, 1.0, 3, tm::Rotation::about({1, 2, 3}, 0.7), {});
  const MeshFeatures f(grid);
  EXPECT_EQ(f.num_patches(), 1u);
  for (std::size_t t = 0; t < grid.num_triangles(); ++t)
    EXPECT_EQ(f.patch_of(t), f.patch_of(0));
  EXPECT_EQ(f.patch_of(0), 0u);  // face id of the patch's lowest triangle
  // Each rim edge of the open grid is a crease of its own (4 sides × 6 edges).
  EXPECT_EQ(f.num_creases(), 24u);
  const TriangleMesh tet = tm::tetrahedron();
  const MeshFeatures g(tet);
  EXPECT_EQ(g.num_patches(), 4u);
  EXPECT_EQ(g.num_creases(), 6u);
  EXPECT_EQ(g.num_corners(), 4u);
  for (std::size_t t = 0; t < 4; ++t)
    EXPECT_EQ(g.patch_of(t), t);
  for (std::size_t v = 0; v < 4; ++v) {
    EXPECT_EQ(feature_kind(g.vertex_feature(v)), FeatureKind::corner);
    EXPECT_EQ(feature_index(g.vertex_feature(v)), v);
    EXPECT_EQ(g.corner_neighbours(v).size(), 6u);  // 3 patches + 3 creases
  }
}

}  // namespace
}  // namespace sagmill::dem
