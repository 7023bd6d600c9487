// Validation against closed forms: a sphere sliding and rolling on a flat floor made of
// many triangles feels, step by step, the same force and torque as on one analytic plane
// (to 1e-9 relative) — with a Hertz normal force and a Mindlin-type tangential spring whose
// history is keyed by the contact's feature id, as the engine keys it. Also the drum's
// volume (divergence theorem) against the analytic volume, and the fill-fraction table of
// the paper's charges (printed for docs/drum.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_bvh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"

namespace sagmill::dem {
namespace {

// A minimal wall law: F_n = k_n δ^{3/2} n; tangential spring ξ += v_t dt (projected onto the
// tangent plane), F_t = −k_t ξ, capped at μ |F_n|. History per feature id.
struct ToyWallLaw {
  double kn = 1e7, kt = 2e6, mu = 0.5;
  std::map<std::uint64_t, Vec3> history;

  // Force and torque (about the centre) on a sphere of radius r with velocity v and spin w.
  std::pair<Vec3, Vec3> apply(const std::vector<WallContact>& contacts, const Vec3& centre,
                              double /*r*/, const Vec3& v, const Vec3& w, double dt) {
    Vec3 force, torque;
    std::map<std::uint64_t, Vec3> next;
    for (const WallContact& c : contacts) {
      const Vec3 n = c.normal;
      const double fn = kn * std::pow(c.overlap, 1.5);
      const Vec3 arm = c.point - centre;
      const Vec3 vc = v + cross(w, arm) - c.wall_velocity;  // contact-point slip velocity
      const Vec3 vt = vc - dot(vc, n) * n;
      Vec3 xi = history.count(c.feature) ? history[c.feature] : Vec3{};
      xi = xi - dot(xi, n) * n + dt * vt;
      Vec3 ft = -kt * xi;
      if (norm(ft) > mu * fn) {
        ft = ft * (mu * fn / norm(ft));
        xi = ft * (-1.0 / kt);
      }
      next[c.feature] = xi;
      const Vec3 f = fn * n + ft;
      force += f;
      torque += cross(arm, f);
    }
    history = std::move(next);
    return {force, torque};
  }
};

TEST(ValidateMeshPlane, SlidingAndRollingOnManyTrianglesFeelsOneAnalyticPlane) {
  // A tilted floor of 2 × 16 × 16 irregular triangles; the analytic plane through it.
  const tm::Rotation rot = tm::Rotation::about({1.0, 0.5, -0.2}, 0.35);
  const Vec3 shift{0.3, -0.2, 0.1};
  const TriangleMesh floor = tm::flat_grid(16, 1.0, 21, rot, shift);
  const MeshFeatures features(floor);
  const MeshBvh bvh(floor);
  const Vec3 n = rot(Vec3{0, 0, 1});
  const Vec3 ex = rot(Vec3{1, 0, 0}), ey = rot(Vec3{0, 1, 0});
  const double r = 0.04, dt = 2e-5;
  ToyWallLaw mesh_law, plane_law;
  // Start 0.8 from the centre, slide at 2 m/s along a direction crossing many edges and
  // vertices while spinning (rolling + slipping), penetration oscillating.
  Vec3 c = shift + (-0.8) * ex + (-0.6) * ey + (r - 5e-4) * n;
  const Vec3 v = 1.6 * ex + 1.2 * ey;
  const Vec3 w = cross(n, v) * (0.7 / r);
  std::vector<std::uint32_t> cand;
  std::size_t edge_crossings = 0;
  std::uint64_t last_tri = ~0ull;
  double max_rel_f = 0.0, max_rel_t = 0.0;
  const int steps = 40000;  // 0.8 s: 1.6 m of travel
  for (int k = 0; k < steps; ++k) {
    const Vec3 ck = c + (k * dt) * v + 2e-4 * std::sin(k * 0.01) * n;
    bvh.candidates(ck, r, 0.0, cand);
    std::vector<WallContact> got;
    sphere_mesh_contacts(features, cand.data(), cand.size(), ck, r, got);
    ASSERT_EQ(got.size(), 1u) << "step " << k;
    WallContact plane;
    const double s = dot(ck - shift, n);
    plane.overlap = r - s;
    plane.normal = n;
    plane.point = ck - s * n;
    plane.feature = 0;
    const auto [fm, tmesh] = mesh_law.apply(got, ck, r, v, w, dt);
    const auto [fp, tp] = plane_law.apply({plane}, ck, r, v, w, dt);
    max_rel_f = std::max(max_rel_f, norm(fm - fp) / norm(fp));
    max_rel_t = std::max(max_rel_t, norm(tmesh - tp) / norm(tp));
    // Which triangle holds the foot point (to count edge crossings along the path).
    for (std::uint32_t t : cand) {
      const auto q = floor.corners(t);
      if (closest_point_on_triangle(ck, q[0], q[1], q[2]).region == TriangleRegion::face) {
        if (t != last_tri) ++edge_crossings;
        last_tri = t;
        break;
      }
    }
  }
  RecordProperty("max_rel_force_error", std::to_string(max_rel_f));
  RecordProperty("max_rel_torque_error", std::to_string(max_rel_t));
  RecordProperty("triangles_crossed", static_cast<int>(edge_crossings));
  std::printf(
      "sliding on %zu triangles: %zu triangle changes, max rel. force error %.3g, "
      "torque %.3g\n",
      floor.num_triangles(), edge_crossings, max_rel_f, max_rel_t);
  EXPECT_GE(edge_crossings, 25u);
  EXPECT_LE(max_rel_f, 1e-9);
  EXPECT_LE(max_rel_t, 1e-9);
}

TEST(ValidateMeshPlane, DrumVolumeByDivergenceTheoremAndFillFractionTable) {
  const DrumParameters p;  // Φ6 × 4 m, 24 × 150 × 150 mm lifters, 20°
  const TriangleMesh m = generate_drum_mesh(p);
  const double v_mesh = -m.signed_volume();
  const double v = drum_volume(p);
  const double v_cyl = 3.14159265358979323846 * 9.0 * 4.0;
  std::printf(
      "drum: cylinder %.4f m³, lifters %.4f m³, analytic interior %.4f m³, mesh %.4f m³ "
      "(rel. diff %.2e), %zu triangles\n",
      v_cyl, v_cyl - v, v, v_mesh, (v_mesh - v) / v, m.num_triangles());
  EXPECT_NEAR(v_mesh, v, 2e-4 * v);
  // The fill-fraction table of the paper's ranges (5000–15000 particles, 50–100 mm).
  std::printf("| particles | size (mm) | solid (m³) | solid fill | bulk fill (0.6) |\n");
  for (int count : {5000, 10000, 15000}) {
    for (int mm : {50, 75, 100}) {
      const ChargeFill f = charge_fill(count, mm * 1e-3, v);
      std::printf("| %d | %d | %.3f | %.2f %% | %.2f %% |\n", count, mm, f.solid_volume_m3,
                  100 * f.solid_fraction, 100 * f.bulk_fraction);
      EXPECT_LT(f.bulk_fraction, 0.15);  // far below the paper's 30–50 % at every corner
    }
  }
}

}  // namespace
}  // namespace sagmill::dem
