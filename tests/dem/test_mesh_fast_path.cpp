// The fast path of the sphere–mesh contact (packed-plane and lateral rejection before the
// exact closest point, the distance field that skips the BVH walk, the blocked cache
// rebuild, the early return on an empty cache) must give exactly the contacts of the
// original rule applied to every triangle of the mesh: the same features, points, normals
// and overlaps, bit for bit. The reference below is the contact rule as it was before the
// fast path (docs/drum.md §4), kept here verbatim on the public MeshFeatures interface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <string>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_bvh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"

namespace sagmill::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kNone = ~0ull;

// --- the reference: the contact rule on all triangles, without any pre-test --------------

struct RefCandidate {
  std::uint64_t feature;
  double distance;
  Vec3 point;
  Vec3 normal;
  std::uint32_t triangle;
  bool dropped;
};

std::vector<WallContact> reference_contacts(const MeshFeatures& features, const Vec3& centre,
                                            double radius) {
  const TriangleMesh& mesh = features.mesh();
  const double tol = features.length_tolerance();
  std::vector<RefCandidate> found;
  for (std::uint32_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& tri = mesh.triangle(t);
    const Vec3& a = mesh.vertex(tri[0]);
    const Vec3& b = mesh.vertex(tri[1]);
    const Vec3& c = mesh.vertex(tri[2]);
    const Vec3& nt = mesh.normal(t);
    const double s_tri = dot(centre - a, nt);
    if (s_tri >= radius || s_tri <= -radius) continue;
    const ClosestPoint cp = closest_point_on_triangle(centre, a, b, c);
    std::uint64_t feature = 0;
    switch (cp.region) {
      case TriangleRegion::face:
        feature = features.patch_of(t);
        break;
      case TriangleRegion::edge0:
        feature = features.edge_feature(mesh.triangle_edges(t)[0]);
        break;
      case TriangleRegion::edge1:
        feature = features.edge_feature(mesh.triangle_edges(t)[1]);
        break;
      case TriangleRegion::edge2:
        feature = features.edge_feature(mesh.triangle_edges(t)[2]);
        break;
      case TriangleRegion::vertex0:
        feature = features.vertex_feature(tri[0]);
        break;
      case TriangleRegion::vertex1:
        feature = features.vertex_feature(tri[1]);
        break;
      case TriangleRegion::vertex2:
        feature = features.vertex_feature(tri[2]);
        break;
    }
    const Vec3 d = centre - cp.point;
    RefCandidate cand{feature, 0.0, {}, {}, t, false};
    if (feature_kind(feature) == FeatureKind::patch) {
      const Vec3& n = features.patch_normal(t);
      const double s = dot(centre - features.patch_point(t), n);
      if (s >= radius || s <= -radius) continue;
      if (cp.region != TriangleRegion::face && norm(d - dot(d, n) * n) > tol) continue;
      cand.distance = s;
      cand.point = centre - s * n;
      cand.normal = n;
    } else {
      const double dist = norm(d);
      if (dist >= radius) continue;
      if (dot(d, nt) < 0.0) continue;
      const bool at_vertex = cp.region == TriangleRegion::vertex0 ||
                             cp.region == TriangleRegion::vertex1 ||
                             cp.region == TriangleRegion::vertex2;
      if (feature_kind(feature) == FeatureKind::crease && at_vertex) {
        const Vec3 dir = features.edge_direction(feature_index(feature));
        if (std::abs(dot(d, dir)) > tol) continue;
      }
      cand.distance = dist;
      cand.point = cp.point;
      cand.normal = dist > 0.0 ? d / dist : nt;
    }
    bool merged = false;
    for (RefCandidate& f : found) {
      if (f.feature != cand.feature) continue;
      if (cand.distance < f.distance ||
          (cand.distance == f.distance && cand.triangle < f.triangle)) {
        f = cand;
      }
      merged = true;
      break;
    }
    if (!merged) found.push_back(cand);
  }
  auto present = [&](std::uint64_t f) {
    return std::any_of(found.begin(), found.end(),
                       [&](const RefCandidate& x) { return x.feature == f; });
  };
  for (RefCandidate& x : found) {
    const FeatureKind kind = feature_kind(x.feature);
    if (kind == FeatureKind::crease) {
      const std::size_t e = feature_index(x.feature);
      x.dropped = present(features.crease_patch(e, 0)) || present(features.crease_patch(e, 1));
    } else if (kind == FeatureKind::corner) {
      for (std::uint64_t nb : features.corner_neighbours(feature_index(x.feature))) {
        if (present(nb)) {
          x.dropped = true;
          break;
        }
      }
    }
  }
  struct Merged {
    std::uint64_t group;
    std::uint64_t feature;
    Vec3 first_normal;
    Vec3 sum;
    double overlap;
    Vec3 point;
    Vec3 normal;
    int members;
  };
  std::vector<Merged> merged;
  const double cos_merge = std::cos(std::min(3.0 * features.smooth_angle(), 1.5));
  std::sort(found.begin(), found.end(),
            [](const RefCandidate& x, const RefCandidate& y) { return x.feature < y.feature; });
  for (const RefCandidate& x : found) {
    if (x.dropped) continue;
    const double overlap = radius - x.distance;
    const std::uint64_t g = features.group_of_feature(x.feature);
    Merged* into = nullptr;
    bool group_taken = false;
    if (g != kNone) {
      for (Merged& m : merged) {
        if (m.group != g) continue;
        group_taken = true;
        if (dot(m.first_normal, x.normal) > cos_merge) {
          into = &m;
          break;
        }
      }
    }
    if (into) {
      into->sum += overlap * x.normal;
      into->members += 1;
      if (overlap > into->overlap) into->overlap = overlap;
      continue;
    }
    const std::uint64_t id = g != kNone && !group_taken ? g : x.feature;
    merged.push_back({g, id, x.normal, overlap * x.normal, overlap, x.point, x.normal, 1});
  }
  std::vector<WallContact> out;
  for (const Merged& m : merged) {
    WallContact wc;
    wc.overlap = m.overlap;
    wc.feature = m.feature;
    if (m.members == 1) {
      wc.point = m.point;
      wc.normal = m.normal;
    } else {
      wc.normal = m.sum / norm(m.sum);
      wc.point = centre - (radius - m.overlap) * wc.normal;
    }
    out.push_back(wc);
  }
  std::sort(out.begin(), out.end(),
            [](const WallContact& a, const WallContact& b) { return a.feature < b.feature; });
  return out;
}

// --- spheres near the surface -------------------------------------------------------------

struct Sphere {
  Vec3 c;
  double r;
};

// Spheres at and near the mesh: a random point of a random triangle (sometimes exactly a
// corner or an edge midpoint, where several triangles meet), moved along the triangle's
// normal by −r … 1.5 r and sideways by up to r; radii 20–60 mm scaled by `scale`.
std::vector<Sphere> near_surface(const TriangleMesh& mesh, int n, unsigned seed,
                                 double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Sphere> out;
  for (int k = 0; k < n; ++k) {
    const auto t = static_cast<std::size_t>(u(rng) * static_cast<double>(mesh.num_triangles())) %
                   mesh.num_triangles();
    const auto& tri = mesh.triangle(t);
    const Vec3 a = mesh.vertex(tri[0]), b = mesh.vertex(tri[1]), c = mesh.vertex(tri[2]);
    double wb = u(rng), wc = u(rng);
    if (wb + wc > 1.0) {
      wb = 1.0 - wb;
      wc = 1.0 - wc;
    }
    Vec3 p = a + wb * (b - a) + wc * (c - a);
    const int kind = static_cast<int>(u(rng) * 6.0);
    if (kind == 0) p = a;              // a shared vertex
    if (kind == 1) p = 0.5 * (a + b);  // the middle of a shared edge
    const double r = scale * (0.02 + 0.04 * u(rng));
    const Vec3& nt = mesh.normal(t);
    double s = r * (-1.0 + 2.5 * u(rng));
    if (kind == 2) s = r - 1e-4 * r;  // a small overlap, straight above the point
    Vec3 side{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    side = side - dot(side, nt) * nt;
    const Vec3 offset = kind <= 2 ? Vec3{} : 2.0 * r * u(rng) * side;
    out.push_back({p + s * nt + offset, r});
  }
  return out;
}

void expect_identical(const std::vector<WallContact>& got, const std::vector<WallContact>& want,
                      const std::string& where) {
  ASSERT_EQ(got.size(), want.size()) << where;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].feature, want[k].feature) << where;
    EXPECT_EQ(got[k].overlap, want[k].overlap) << where;
    EXPECT_EQ(got[k].point, want[k].point) << where;
    EXPECT_EQ(got[k].normal, want[k].normal) << where;
  }
}

std::vector<std::uint32_t> all_triangles(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> all(mesh.num_triangles());
  std::iota(all.begin(), all.end(), 0u);
  return all;
}

// Compares, per sphere, the reference with the fast path on all triangles, on the BVH's
// candidates and on a cache built with a skin; returns the number of contacts seen.
std::size_t compare_on(const TriangleMesh& mesh, const std::vector<Sphere>& spheres,
                       const std::string& name) {
  const MeshFeatures features(mesh);
  const MeshBvh bvh(mesh);
  const std::vector<std::uint32_t> all = all_triangles(mesh);
  std::vector<std::uint32_t> cand;
  std::vector<WallContact> got;
  std::size_t contacts = 0;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const Sphere& s = spheres[k];
    const std::vector<WallContact> want = reference_contacts(features, s.c, s.r);
    contacts += want.size();
    const std::string where = name + " sphere " + std::to_string(k);
    got.clear();
    sphere_mesh_contacts(features, all.data(), all.size(), s.c, s.r, got);
    expect_identical(got, want, where + " (all triangles)");
    for (double skin : {0.0, 0.5 * s.r, 2.0 * s.r}) {
      bvh.candidates(s.c, s.r, skin, cand);
      got.clear();
      sphere_mesh_contacts(features, cand.data(), cand.size(), s.c, s.r, got);
      expect_identical(got, want, where + " (BVH candidates, skin " + std::to_string(skin) + ")");
    }
  }
  return contacts;
}

TEST(MeshFastPath, DefaultDrumContactsEqualTheReferenceOnAllTriangles) {
  const TriangleMesh mesh = generate_drum_mesh(DrumParameters{});
  const auto spheres = near_surface(mesh, 4000, 11);
  const std::size_t contacts = compare_on(mesh, spheres, "default drum");
  EXPECT_GT(contacts, 1500u);  // most spheres touch something: the test means something
}

TEST(MeshFastPath, SmallDrumAndTiltedGridsEqualTheReference) {
  EXPECT_GT(
      compare_on(generate_drum_mesh(tm::small_drum()),
                 near_surface(generate_drum_mesh(tm::small_drum()), 3000, 5, 0.5), "small drum"),
      1000u);
  // Many irregular coplanar triangles, tilted: one patch, all edges and vertices flat.
  const TriangleMesh grid =
      tm::flat_grid(12, 0.5, 3, tm::Rotation::about({1, 2, 3}, 0.7), {0.2, -0.1, 0.4});
  EXPECT_GT(compare_on(grid, near_surface(grid, 3000, 8, 2.0), "tilted grid"), 1000u);
  // Nearly coplanar: the same grid with the vertices moved off the plane by up to 1e-8 m, so
  // the triangles' own planes differ from the patch plane (within the 1e-6 rad tolerance).
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1e-8, 1e-8);
  std::vector<Vec3> v = grid.vertices();
  const Vec3 n = grid.normal(0);
  for (Vec3& p : v)
    p += u(rng) * n;
  const TriangleMesh wavy(std::move(v), grid.triangles(), "wavy grid");
  EXPECT_GT(compare_on(wavy, near_surface(wavy, 3000, 9, 2.0), "nearly coplanar grid"), 1000u);
  // One patch whose triangles are not exactly in its plane: vertices 1e-10 m off it
  // (within the patch tolerance, 1e-9 × size), so their own normals differ from the patch's.
  std::vector<Vec3> v2 = grid.vertices();
  for (Vec3& p : v2)
    p += 0.01 * u(rng) * n;
  const TriangleMesh rough(std::move(v2), grid.triangles(), "rough grid");
  const MeshFeatures rough_features(rough);
  EXPECT_EQ(rough_features.num_patches(), 1u);
  EXPECT_GT(rough_features.patch_deviation(), 0.0);
  EXPECT_GT(compare_on(rough, near_surface(rough, 3000, 10, 2.0), "one rough patch"), 1000u);
  EXPECT_GT(
      compare_on(tm::tetrahedron(), near_surface(tm::tetrahedron(), 2000, 4, 3.0), "tetrahedron"),
      500u);
}

// Spheres near the drum's surface (drum frame at t = 0) plus 1001 in the open interior, as
// the coordinate arrays MeshDrumWall::rebuild takes.
struct DrumSpheres {
  std::vector<double> x, y, z, r;
  std::size_t size() const { return x.size(); }
};
DrumSpheres drum_spheres(const TriangleMesh& mesh, unsigned surface_seed, std::mt19937& rng) {
  std::vector<Sphere> spheres = near_surface(mesh, 2500, surface_seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 1001; ++k) {
    const double rho = 2.9 * std::sqrt(u(rng)), a = 2 * kPi * u(rng);
    spheres.push_back({{rho * std::cos(a), rho * std::sin(a), 4.0 * u(rng)}, 0.0375});
  }
  DrumSpheres d;
  for (const Sphere& sp : spheres) {
    d.x.push_back(sp.c.x);
    d.y.push_back(sp.c.y);
    d.z.push_back(sp.c.z);
    d.r.push_back(sp.r);
  }
  return d;
}

TEST(MeshFastPath, TurningDrumWallEqualsTheReferenceInTheWorldFrame) {
  // Through MeshDrumWall: blocked rebuild, cache (n not a multiple of the block size),
  // early return on empty caches, rotation back to the world frame. No persistence: every
  // cache is queried anew at each rebuild and must equal the BVH's candidates exactly.
  const TriangleMesh mesh = generate_drum_mesh(DrumParameters{});
  MeshDrumWallOptions exact;
  exact.persistence_m = 0.0;
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(1.5));
  MeshDrumWall w(mesh, motion, 0, exact);
  const MeshBvh bvh(mesh);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DrumSpheres spheres = drum_spheres(mesh, 21, rng);
  std::vector<double>&x = spheres.x, &y = spheres.y, &z = spheres.z, &r = spheres.r;
  const std::size_t n = spheres.size();
  const double skin = 0.02;
  motion->advance_to(0.0);
  w.rebuild(n, x.data(), y.data(), z.data(), r.data(), skin);
  // The cache holds exactly the BVH's candidates within r + skin + allowance (= skin).
  std::vector<std::uint32_t> cand;
  std::size_t empty = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bvh.candidates({x[i], y[i], z[i]}, r[i], 2.0 * skin, cand);
    ASSERT_EQ(w.cached_candidates(i), cand) << "sphere " << i;
    empty += cand.empty() ? 1 : 0;
  }
  EXPECT_GT(empty, 900u);
  const MeshFeatures& f = w.features();
  std::vector<WallContact> got;
  std::size_t contacts = 0;
  for (double t : {0.0, 0.001, 0.003}) {
    motion->advance_to(t);
    for (std::size_t i = 0; i < n; ++i) {
      got.clear();
      const Vec3 c{x[i], y[i], z[i]};
      w.find_contacts(i, c, r[i], got);
      std::vector<WallContact> want = reference_contacts(f, w.motion().to_drum(c), r[i]);
      for (WallContact& k : want) {
        k.point = w.motion().to_world(k.point);
        k.normal = w.motion().to_world(k.normal);
      }
      expect_identical(got, want, "t " + std::to_string(t) + " sphere " + std::to_string(i));
      for (const WallContact& k : got)
        EXPECT_EQ(k.wall_velocity, w.motion().wall_velocity(k.point));
      contacts += want.size();
    }
  }
  EXPECT_EQ(w.stale_queries(), 0u);
  EXPECT_GT(contacts, 1000u);

  // Later rebuilds: the drum has turned and the spheres moved by 0 … 1.5 skins in random
  // directions (some reuse the wide candidate balls of the first rebuild, some query
  // afresh). The cache must still equal the BVH's candidates, sphere by sphere.
  for (int round = 0; round < 3; ++round) {
    const double t = 0.01 * (round + 1);
    motion->advance_to(t);
    for (std::size_t i = 0; i < n; ++i) {
      const double step = 1.5 * skin * u(rng) * u(rng);
      Vec3 dir{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      dir = dir / norm(dir);
      x[i] += step * dir.x;
      y[i] += step * dir.y;
      z[i] += step * dir.z;
    }
    w.rebuild(n, x.data(), y.data(), z.data(), r.data(), skin);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 c{x[i], y[i], z[i]};
      bvh.candidates(w.motion().to_drum(c), r[i], 2.0 * skin, cand);
      ASSERT_EQ(w.cached_candidates(i), cand) << "round " << round << " sphere " << i;
      got.clear();
      w.find_contacts(i, c, r[i], got);
      std::vector<WallContact> want = reference_contacts(f, w.motion().to_drum(c), r[i]);
      for (WallContact& k : want) {
        k.point = w.motion().to_world(k.point);
        k.normal = w.motion().to_world(k.normal);
      }
      expect_identical(got, want,
                       "round " + std::to_string(round) + " sphere " + std::to_string(i));
    }
  }
  EXPECT_EQ(w.stale_queries(), 0u);
}

TEST(MeshFastPath, DistanceFieldNeverExceedsTheExactDistance) {
  for (const TriangleMesh& mesh : {generate_drum_mesh(DrumParameters{}),
                                   generate_drum_mesh(tm::small_drum()), tm::tetrahedron()}) {
    const MeshBvh bvh(mesh);
    const Aabb& box = mesh.bounds();
    const Vec3 e = box.extent();
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-0.1, 1.1);
    std::vector<double> exact(3000), bound(3000);
    for (std::size_t k = 0; k < exact.size(); ++k) {
      const Vec3 p{box.min.x + u(rng) * e.x, box.min.y + u(rng) * e.y, box.min.z + u(rng) * e.z};
      exact[k] = 1e300;
      for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
        const auto& tri = mesh.triangle(t);
        const ClosestPoint cp = closest_point_on_triangle(p, mesh.vertex(tri[0]),
                                                          mesh.vertex(tri[1]), mesh.vertex(tri[2]));
        exact[k] = std::min(exact[k], norm(p - cp.point));
      }
      bound[k] = bvh.distance_lower_bound(p);
      ASSERT_LE(bound[k], exact[k]) << "point " << k;
    }
    // The field is useful too: mostly within a factor 2 of the exact distance, up to its cap
    // (6 cells, the largest bound it gives).
    const double cap = *std::max_element(bound.begin(), bound.end());
    EXPECT_GT(cap, 0.0);
    std::size_t useful = 0;
    for (std::size_t k = 0; k < exact.size(); ++k)
      useful += bound[k] >= 0.5 * std::min(exact[k], cap) ? 1 : 0;
    EXPECT_GT(useful, exact.size() / 3);
  }
  // At the default drum's axis (3 m from the shell, 2 m from the end walls) the bound is
  // its cap, 6 cells of ~41 mm: a charge in the drum's interior skips the tree walk.
  const MeshBvh drum(generate_drum_mesh(DrumParameters{}));
  EXPECT_GT(drum.distance_lower_bound({0.0, 0.0, 2.0}), 0.2);
  EXPECT_EQ(drum.distance_lower_bound({10.0, 0.0, 2.0}), 0.0);  // outside the field: no claim
}

// With a persistence of half a skin most caches survive a rebuild after small moves; a kept cache
// must still hold every triangle the sphere can touch in the next interval (all within
// r + skin + allowance of its centre now), and the contacts must equal the reference.
TEST(MeshFastPath, KeptCachesStayCompleteAcrossRebuilds) {
  const TriangleMesh mesh = generate_drum_mesh(DrumParameters{});
  const double omega = 1.5;
  const double skin = 0.02;  // allowance = skin: one interval moves a centre ≤ 2 skin
  MeshDrumWallOptions options;
  options.persistence_m = 0.5 * skin;
  const auto motion = std::make_shared<DrumMotion>(OmegaSchedule::constant(omega));
  MeshDrumWall w(mesh, motion, 0, options);
  const MeshBvh bvh(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DrumSpheres spheres = drum_spheres(mesh, 31, rng);
  std::vector<double>&x = spheres.x, &y = spheres.y, &z = spheres.z, &r = spheres.r;
  const std::size_t n = spheres.size();
  motion->advance_to(0.0);
  w.rebuild(n, x.data(), y.data(), z.data(), r.data(), skin);
  EXPECT_EQ(w.kept_caches(), 0u);
  const MeshFeatures& f = w.features();
  std::vector<std::uint32_t> cand;
  std::vector<WallContact> got;
  std::size_t kept_total = 0, contacts = 0;
  double t = 0.0;
  for (int round = 0; round < 6; ++round) {
    // Rotate with the drum (riding on the shell) plus a small drift of up to skin/4; a
    // few spheres jump by 3 skins and must be queried anew.
    const double dt = 0.002;
    t += dt;
    const double c = std::cos(omega * dt), s = std::sin(omega * dt);
    for (std::size_t i = 0; i < n; ++i) {
      const double xr = c * x[i] - s * y[i], yr = s * x[i] + c * y[i];
      const double step = (i % 97 == 0 ? 3.0 : 0.25 * u(rng)) * skin;
      Vec3 dir{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      dir = dir / norm(dir);
      x[i] = xr + step * dir.x;
      y[i] = yr + step * dir.y;
      z[i] += step * dir.z;
    }
    motion->advance_to(t);
    w.rebuild(n, x.data(), y.data(), z.data(), r.data(), skin);
    kept_total += w.kept_caches();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 wc{x[i], y[i], z[i]};
      const Vec3 cd = w.motion().to_drum(wc);
      bvh.candidates(cd, r[i], 2.0 * skin, cand);
      const std::vector<std::uint32_t> have = w.cached_candidates(i);
      for (const std::uint32_t id : cand) {
        ASSERT_TRUE(std::binary_search(have.begin(), have.end(), id))
            << "round " << round << " sphere " << i << " lacks triangle " << id;
      }
      got.clear();
      w.find_contacts(i, wc, r[i], got);
      std::vector<WallContact> want = reference_contacts(f, cd, r[i]);
      for (WallContact& k : want) {
        k.point = w.motion().to_world(k.point);
        k.normal = w.motion().to_world(k.normal);
      }
      expect_identical(got, want,
                       "round " + std::to_string(round) + " sphere " + std::to_string(i));
      contacts += want.size();
    }
  }
  EXPECT_EQ(w.stale_queries(), 0u);
  EXPECT_GT(contacts, 1000u);
  // Riding spheres drift ≤ skin/4 per round against a persistence of skin/2: most caches are
  // kept at most rebuilds; the jumpers never are.
  EXPECT_GT(kept_total, 6 * n / 2);
  EXPECT_LT(kept_total, 6 * (n - n / 97));
}

}  // namespace
}  // namespace sagmill::dem
