#pragma once
// Small meshes for the drum-geometry tests, generated in code.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem::tm {

/// A rotation (unit quaternion applied as a matrix) for tilting test meshes.
struct Rotation {
  double m[3][3];
  static Rotation about(Vec3 axis, double angle) {
    axis = axis / norm(axis);
    const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
    const double x = axis.x, y = axis.y, z = axis.z;
    return {{{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
             {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
             {t * x * z - s * y, t * y * z + s * x, t * z * z + c}}};
  }
  Vec3 operator()(const Vec3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z,
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
  }
};

/// A flat square [−half, half]² in the plane z = 0 (normal +z), n × n cells, each cell split
/// along a random diagonal; interior vertices are jittered within the plane so that the
/// triangles are irregular. Then rotated by `rot` and shifted by `shift`.
inline TriangleMesh flat_grid(int n, double half, unsigned seed, const Rotation& rot,
                              const Vec3& shift, double jitter = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Vec3> v;
  const double h = 2.0 * half / n;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      double x = -half + i * h, y = -half + j * h;
      if (i > 0 && i < n && j > 0 && j < n && jitter > 0.0) {
        x += jitter * h * u(rng);
        y += jitter * h * u(rng);
      }
      v.push_back(rot(Vec3{x, y, 0.0}) + shift);
    }
  }
  std::vector<TriangleMesh::Triangle> t;
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const auto a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng() & 1u) {
        t.push_back({a, b, c});
        t.push_back({a, c, d});
      } else {
        t.push_back({a, b, d});
        t.push_back({b, c, d});
      }
    }
  }
  return TriangleMesh(std::move(v), std::move(t), "flat grid");
}

/// A fan of `k` triangles around the vertex at the origin in the plane z = 0 (normal +z).
inline TriangleMesh flat_fan(int k, double radius) {
  std::vector<Vec3> v{{0.0, 0.0, 0.0}};
  for (int i = 0; i < k; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / k;
    v.push_back({radius * std::cos(a), radius * std::sin(a), 0.0});
  }
  std::vector<TriangleMesh::Triangle> t;
  for (int i = 0; i < k; ++i) {
    t.push_back(
        {0u, static_cast<std::uint32_t>(1 + i), static_cast<std::uint32_t>(1 + (i + 1) % k)});
  }
  return TriangleMesh(std::move(v), std::move(t), "flat fan");
}

/// The mesh with every vertex mapped by f (exact arithmetic for permutations and shifts).
template <class F>
TriangleMesh mapped(const TriangleMesh& m, F&& f) {
  std::vector<Vec3> v;
  for (const Vec3& p : m.vertices())
    v.push_back(f(p));
  return TriangleMesh(std::move(v), m.triangles(), "mapped");
}

/// Appends mesh b to mesh a (vertices with equal positions are not merged unless `weld`).
inline TriangleMesh merge(const TriangleMesh& a, const TriangleMesh& b, bool weld = true) {
  std::vector<Vec3> v = a.vertices();
  std::vector<TriangleMesh::Triangle> t = a.triangles();
  std::vector<std::uint32_t> map(b.num_vertices());
  for (std::size_t i = 0; i < b.num_vertices(); ++i) {
    map[i] = static_cast<std::uint32_t>(v.size());
    if (weld) {
      for (std::size_t k = 0; k < a.num_vertices(); ++k) {
        if (a.vertex(k) == b.vertex(i)) {
          map[i] = static_cast<std::uint32_t>(k);
          break;
        }
      }
    }
    if (map[i] == v.size()) v.push_back(b.vertex(i));
  }
  for (const auto& tri : b.triangles())
    t.push_back({map[tri[0]], map[tri[1]], map[tri[2]]});
  return TriangleMesh(std::move(v), std::move(t), "merged");
}

/// A small drum for fast tests: Φ1 × 0.5 m, 8 lifters.
inline DrumParameters small_drum() {
  DrumParameters p;
  p.diameter_m = 1.0;
  p.length_m = 0.5;
  p.shell_segments = 48;
  p.axial_segments = 2;
  p.lifters.count = 8;
  p.lifters.height_m = 0.05;
  p.lifters.top_width_m = 0.04;
  p.lifters.face_angle_deg = 15.0;
  return p;
}

/// A regular tetrahedron-like closed mesh (4 vertices, 4 faces, inward normals), 1 m big.
inline TriangleMesh tetrahedron() {
  std::vector<Vec3> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // Inward normals: each face wound clockwise seen from outside.
  std::vector<TriangleMesh::Triangle> t{{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return TriangleMesh(std::move(v), std::move(t), "tetrahedron");
}

}  // namespace sagmill::dem::tm
