// The Bullet-built BVH: candidates equal brute force, the re-entrant traversal equals
// Bullet's own, and concurrent OpenMP queries equal serial ones.
#include <gtest/gtest.h>

#include <omp.h>

#include <random>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_bvh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"

namespace sagmill::dem {
namespace {

std::vector<std::uint32_t> brute_aabb(const TriangleMesh& m, const Aabb& box) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t t = 0; t < m.num_triangles(); ++t) {
    if (m.triangle_bounds(t).overlaps(box)) out.push_back(t);
  }
  return out;
}

std::vector<std::uint32_t> brute_sphere(const TriangleMesh& m, const Vec3& c, double reach) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t t = 0; t < m.num_triangles(); ++t) {
    const auto k = m.corners(t);
    if (norm(c - closest_point_on_triangle(c, k[0], k[1], k[2]).point) <= reach) out.push_back(t);
  }
  return out;
}

Vec3 random_point_in_drum(std::mt19937& rng, double R, double L) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double rho = R * std::sqrt(u(rng)) * 1.02, a = 6.283185307179586 * u(rng);
  return {rho * std::cos(a), rho * std::sin(a), L * (1.1 * u(rng) - 0.05)};
}

TEST(MeshBvh, AabbQueriesEqualBruteForceAndBulletsOwnTraversal) {
  const TriangleMesh m = generate_drum_mesh(DrumParameters{});
  const MeshBvh bvh(m);
  EXPECT_EQ(bvh.num_triangles(), m.num_triangles());
  EXPECT_EQ(bvh.num_trees(), 1u);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> size(0.0, 0.5);
  std::vector<std::uint32_t> got, bullet;
  std::size_t nonempty = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 c = random_point_in_drum(rng, 3.0, 4.0);
    const Vec3 h{size(rng), size(rng), size(rng)};
    Aabb box;
    box.min = c - h;
    box.max = c + h;
    bvh.query_aabb(box, got);
    bvh.query_aabb_bullet(box, bullet);
    const auto want = brute_aabb(m, box);
    ASSERT_EQ(got, want) << "query " << k;
    ASSERT_EQ(bullet, want) << "query " << k;
    nonempty += want.empty() ? 0 : 1;
  }
  EXPECT_GT(nonempty, 200u);
}

TEST(MeshBvh, SphereCandidatesEqualBruteForceDistance) {
  const TriangleMesh m = generate_drum_mesh(DrumParameters{});
  const MeshBvh bvh(m);
  std::mt19937 rng(2);
  std::vector<std::uint32_t> got;
  std::size_t total = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 c = random_point_in_drum(rng, 3.0, 4.0);
    const double r = 0.025 + 0.025 * (k % 3), skin = 0.3 * r;
    bvh.candidates(c, r, skin, got);
    ASSERT_EQ(got, brute_sphere(m, c, r + skin)) << "query " << k;
    total += got.size();
  }
  EXPECT_GT(total, 100u);
}

TEST(MeshBvh, ConcurrentOpenMpQueriesEqualSerialQueries) {
  const TriangleMesh m = generate_drum_mesh(DrumParameters{});
  const MeshBvh bvh(m);
  std::mt19937 rng(3);
  const int n = 4000;
  std::vector<Vec3> centres(n);
  for (auto& c : centres)
    c = random_point_in_drum(rng, 3.0, 4.0);
  std::vector<std::vector<std::uint32_t>> serial(n), parallel(n);
  for (int i = 0; i < n; ++i)
    bvh.candidates(centres[i], 0.04, 0.02, serial[i]);
  for (int rep = 0; rep < 3; ++rep) {
#pragma omp parallel for num_threads(4) schedule(dynamic, 7)
    for (int i = 0; i < n; ++i) {
      bvh.candidates(centres[i], 0.04, 0.02, parallel[i]);
      Aabb box;
      box.min = centres[i] - Vec3{0.1, 0.1, 0.1};
      box.max = centres[i] + Vec3{0.1, 0.1, 0.1};
      std::vector<std::uint32_t> tmp;
      bvh.query_aabb(box, tmp);
    }
    for (int i = 0; i < n; ++i)
      ASSERT_EQ(parallel[i], serial[i]) << i;
  }
}

TEST(MeshBvh, MeshesSplitIntoSeveralBulletTreesGiveTheSameAnswers) {
  // Bullet's 2^21 − 1 triangles per tree, exercised with a small limit: 8160 triangles in 82
  // trees of at most 100 must give exactly what one tree gives.
  const TriangleMesh m = generate_drum_mesh(DrumParameters{});
  const MeshBvh one(m), many(m, 100);
  EXPECT_EQ(one.num_trees(), 1u);
  EXPECT_EQ(many.num_trees(), (m.num_triangles() + 99) / 100);
  std::mt19937 rng(8);
  std::vector<std::uint32_t> a, b, c;
  for (int k = 0; k < 300; ++k) {
    const Vec3 p = random_point_in_drum(rng, 3.0, 4.0);
    one.candidates(p, 0.05, 0.05, a);
    many.candidates(p, 0.05, 0.05, b);
    ASSERT_EQ(a, b);
    Aabb box;
    box.min = p - Vec3{0.3, 0.2, 0.4};
    box.max = p + Vec3{0.3, 0.2, 0.4};
    many.query_aabb_bullet(box, c);
    ASSERT_EQ(c, brute_aabb(m, box));
  }
}

TEST(MeshBvh, TinyMeshAndSingleTriangle) {
  const TriangleMesh one({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const MeshBvh bvh(one);
  std::vector<std::uint32_t> got;
  bvh.candidates({0.2, 0.2, 0.05}, 0.1, 0.0, got);
  EXPECT_EQ(got, std::vector<std::uint32_t>{0});
  bvh.candidates({0.2, 0.2, 0.5}, 0.1, 0.0, got);
  EXPECT_TRUE(got.empty());
  EXPECT_THROW(MeshBvh(TriangleMesh{}), std::exception);
}

}  // namespace
}  // namespace sagmill::dem
