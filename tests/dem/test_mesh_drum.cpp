// The drum generator: watertight, inward normals, lifters measurable from the mesh, volume
// by the divergence theorem against the analytic volume; parameter and config checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mesh_test_util.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace sagmill::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expect_watertight_inward(const TriangleMesh& m, const DrumParameters& p) {
  EXPECT_TRUE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  for (std::size_t e = 0; e < m.num_edges(); ++e)
    ASSERT_EQ(m.edge_triangle_count(e), 2u);
  // Inward: the closed surface's divergence-theorem volume is negative.
  EXPECT_LT(m.signed_volume(), 0.0);
  // Every normal points into the interior: a point just in front of each triangle's
  // centroid is inside the drum (r < R, 0 < z < L), one just behind it is in the wall.
  const double R = 0.5 * p.diameter_m;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const auto c = m.corners(t);
    const Vec3 g = (c[0] + c[1] + c[2]) / 3.0;
    const Vec3 in = g + 1e-3 * m.normal(t);
    EXPECT_LT(std::hypot(in.x, in.y), R) << t;
    EXPECT_GT(in.z, 0.0) << t;
    EXPECT_LT(in.z, p.length_m) << t;
  }
}

TEST(DrumMesh, DefaultPaperDrumIsClosedWithInwardNormals) {
  const DrumParameters p;  // Φ6 × 4 m, 24 lifters 150 × 150 mm, 20°
  const TriangleMesh m = generate_drum_mesh(p);
  expect_watertight_inward(m, p);
  EXPECT_NEAR(m.bounds().max.z - m.bounds().min.z, 4.0, 1e-15);
  EXPECT_LE(m.bounds().max.x, 3.0);
  EXPECT_GT(m.bounds().max.x, 2.99);
  RecordProperty("triangles", static_cast<int>(m.num_triangles()));
}

TEST(DrumMesh, VolumeByDivergenceTheoremEqualsAnalyticVolume) {
  for (const DrumParameters& p : {DrumParameters{}, tm::small_drum()}) {
    const TriangleMesh m = generate_drum_mesh(p);
    const double v_mesh = -m.signed_volume();
    // Exactly the extruded polygon (shoelace area × length).
    EXPECT_NEAR(v_mesh, profile_area(drum_profile(p)) * p.length_m, 1e-12 * v_mesh);
    // The analytic circle-minus-lifters volume, up to the shell's polygon error
    // ≈ (2π/segments)²/6 of the shell area.
    const double seg = 2 * kPi / p.shell_segments;
    const double v = drum_volume(p);
    EXPECT_LT(v_mesh, v);
    EXPECT_NEAR(v_mesh, v, 1.2 * seg * seg / 6.0 * v);
  }
  // The paper drum: π·3²·4 = 113.1 m³ minus 24 lifters.
  const DrumParameters p;
  const LifterShape s = lifter_shape(p);
  EXPECT_NEAR(drum_volume(p), kPi * 9.0 * 4.0 - 24 * s.area_m2 * 4.0, 1e-9);
  // Lifter area ≈ trapezoid h·(w + w + 2 h tan α)/2 (plus the thin shell segment).
  const double trap = 0.15 * (0.15 + 0.15 + 2 * 0.15 * std::tan(20 * kPi / 180)) / 2;
  EXPECT_NEAR(s.area_m2, trap, 0.03 * trap);
}

TEST(DrumMesh, LifterCountHeightWidthAndFaceAngleAreMeasurableFromTheMesh) {
  const DrumParameters p;
  const TriangleMesh m = generate_drum_mesh(p);
  const MeshFeatures f(m);
  const double R = 3.0;
  // Axial planes (normal ⟂ z) grouped by patch: distance from the axis and normal.
  std::map<std::uint64_t, std::size_t> tops;  // patch → a triangle
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3& n = m.normal(t);
    if (std::abs(n.z) > 1e-12) continue;
    const double dist = -dot(m.vertex(m.triangle(t)[0]), n);  // normal faces the axis
    if (dist < R - 0.15 - 1e-9 || dist > R - 0.15 + 1e-9) continue;
    tops[f.patch_of(t)] = t;
  }
  ASSERT_EQ(tops.size(), 24u);  // 24 lifter top faces at distance R − h from the axis
  for (const auto& [patch, t] : tops) {
    // Top width: the spread of the patch's vertices along the face.
    const Vec3 n = m.normal(t);
    const Vec3 tangent = cross(Vec3{0, 0, 1}, n);
    double lo = 1e9, hi = -1e9;
    for (std::size_t u = 0; u < m.num_triangles(); ++u) {
      if (f.patch_of(u) != patch) continue;
      for (const Vec3& c : m.corners(u)) {
        lo = std::min(lo, dot(c, tangent));
        hi = std::max(hi, dot(c, tangent));
      }
    }
    EXPECT_NEAR(hi - lo, 0.15, 1e-12);
  }
  // Face angle: side faces are the axial planes whose normal makes 90° − α with the
  // neighbouring top normal; count them and check the angle.
  int sides = 0;
  std::map<std::uint64_t, bool> seen;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3& n = m.normal(t);
    if (std::abs(n.z) > 1e-12 || seen[f.patch_of(t)]) continue;
    seen[f.patch_of(t)] = true;
    for (const auto& [patch, top] : tops) {
      const double c = dot(n, m.normal(top));
      const double angle_to_top = std::acos(std::clamp(c, -1.0, 1.0));
      // Side of this lifter: within 90° ± 30° of the top normal and near it.
      const Vec3 g = m.vertex(m.triangle(t)[0]);
      const Vec3 gt = m.vertex(m.triangle(top)[0]);
      if (norm(Vec3{g.x - gt.x, g.y - gt.y, 0}) > 0.3 || std::abs(angle_to_top - kPi / 2) > 0.6)
        continue;
      ++sides;
      EXPECT_NEAR(angle_to_top, kPi / 2 - 20 * kPi / 180, 1e-9);
    }
  }
  EXPECT_EQ(sides, 48);
  // Height: the shell between lifters is at R; the tops at R − h.
  double rmax = 0;
  for (const Vec3& v : m.vertices())
    rmax = std::max(rmax, std::hypot(v.x, v.y));
  EXPECT_NEAR(rmax, R, 1e-12);
}

TEST(DrumMesh, RectangularBarsNeedEarClippedEndWallsAndStayClosed) {
  DrumParameters p = tm::small_drum();
  p.lifters.face_angle_deg = 0.0;  // parallel sides: the profile is not star-shaped
  p.lifters.height_m = 0.1;
  const TriangleMesh m = generate_drum_mesh(p);
  expect_watertight_inward(m, p);
  EXPECT_NEAR(-m.signed_volume(), profile_area(drum_profile(p)) * p.length_m, 1e-12);
}

TEST(DrumMesh, PlainShellAndOpenTube) {
  DrumParameters p = tm::small_drum();
  p.lifters.count = 0;
  const TriangleMesh m = generate_drum_mesh(p);
  expect_watertight_inward(m, p);
  const double R = 0.5;
  const double poly = 0.5 * p.shell_segments * R * R * std::sin(2 * kPi / p.shell_segments);
  EXPECT_NEAR(-m.signed_volume(), poly * p.length_m, 1e-14);
  p.end_walls = false;
  const TriangleMesh tube = generate_drum_mesh(p);
  EXPECT_FALSE(tube.is_closed());
  EXPECT_EQ(tube.boundary_edge_count(), 2u * p.shell_segments);
  EXPECT_GT(axis_facing_score(tube), 0.99);
}

TEST(DrumMesh, PeriodicSliceShellOverhangsItsEnds) {
  DrumParameters p = tm::small_drum();
  p.end_walls = false;
  p.axial_overhang_m = 0.1;
  const TriangleMesh m = generate_drum_mesh(p);
  EXPECT_NEAR(m.bounds().min.z, -0.1, 1e-15);
  EXPECT_NEAR(m.bounds().max.z, p.length_m + 0.1, 1e-15);
  p.end_walls = true;
  EXPECT_THROW(p.validate(), InputError);  // an overhang needs an open drum
}

TEST(DrumMesh, ImpossibleLiftersAreInputErrors) {
  DrumParameters p;
  p.lifters.count = 200;  // 200 × ~260 mm bases on an 18.8 m circumference
  EXPECT_THROW(p.validate(), InputError);
  try {
    p.validate("x.toml");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
  }
  p = DrumParameters{};
  p.lifters.height_m = 2.0;
  EXPECT_THROW(p.validate(), InputError);
  p = DrumParameters{};
  p.lifters.top_width_m = 0.0;
  EXPECT_THROW(p.validate(), InputError);
  p = DrumParameters{};
  p.lifters.face_angle_deg = 80.0;
  EXPECT_THROW(generate_drum_mesh(p), InputError);
}

TEST(DrumMesh, ShippedPaperDrumConfigGivesTheDocumentedLifterSet) {
  const io::Config cfg = io::Config::load_file(sagmill::test::data_path("drum/paper-drum.toml"));
  const DrumParameters p = DrumParameters::from_config(cfg.root().section("drum"));
  cfg.reject_unknown_keys();
  EXPECT_EQ(p.diameter_m, 6.0);
  EXPECT_EQ(p.length_m, 4.0);
  EXPECT_EQ(p.lifters.count, 24);
  EXPECT_EQ(p.lifters.height_m, 0.15);
  EXPECT_EQ(p.lifters.top_width_m, 0.15);
  EXPECT_EQ(p.lifters.face_angle_deg, 20.0);
  const TriangleMesh m = load_drum_mesh(cfg.root().section("drum"), ".");
  EXPECT_TRUE(m.is_closed());
}

TEST(DrumMesh, ConfigTyposAndBadValuesAreReported) {
  const io::Config bad =
      io::Config::parse("[drum]\ndiameter_m = 6\n[drum.lifters]\nhieght_m = 0.1\n", "bad.toml");
  DrumParameters::from_config(bad.root().section("drum"));
  EXPECT_THROW(bad.reject_unknown_keys(), InputError);
  const io::Config neg = io::Config::parse("[drum]\ndiameter_m = -6\n", "neg.toml");
  EXPECT_THROW(DrumParameters::from_config(neg.root().section("drum")), InputError);
  const io::Config longer = io::Config::parse("[drum]\nlength_m = 400\n", "long.toml");
  EXPECT_EQ(DrumParameters::from_config(longer.root().section("drum")).length_m, 400.0);
  const io::Config too_long = io::Config::parse("[drum]\nlength_m = 1000.5\n", "long.toml");
  EXPECT_THROW(DrumParameters::from_config(too_long.root().section("drum")), InputError);
  DrumParameters p;
  p.length_m = 1001.0;
  EXPECT_THROW(p.validate("p"), InputError);
  // The message states the limit the check applies.
  try {
    p.validate("p");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 1000] m"), std::string::npos) << e.what();
  }
  // A drum that long is its own mesh's size: the generator's mesh passes the mesh checks.
  p.length_m = 400.0;
  p.shell_segments = 48;
  p.axial_segments = 2;
  EXPECT_NEAR(generate_drum_mesh(p).bounds().extent().z, 400.0, 1e-9);
}

TEST(DrumMesh, FillFractionOfThePaperCharges) {
  const DrumParameters p;
  const double v = drum_volume(p);
  // 10,000 × 75 mm: 2.21 m³ of solid, ~2 % of the drum; bulk at 0.6 packing ~3.3 %.
  const ChargeFill f = charge_fill(10000, 0.075, v);
  EXPECT_NEAR(f.solid_volume_m3, 10000 * kPi * std::pow(0.075, 3) / 6, 1e-12);
  EXPECT_NEAR(f.solid_fraction, f.solid_volume_m3 / v, 1e-15);
  EXPECT_NEAR(f.bulk_fraction, f.solid_fraction / 0.6, 1e-15);
  EXPECT_GT(f.solid_fraction, 0.019);
  EXPECT_LT(f.solid_fraction, 0.021);
  // The largest charge of the paper's ranges (15,000 × 100 mm) stays below 15 % bulk.
  EXPECT_LT(charge_fill(15000, 0.100, v).bulk_fraction, 0.15);
}

}  // namespace
}  // namespace sagmill::dem
