#pragma once
// An indexed triangle mesh with the adjacency a sphere–mesh contact needs: per-triangle
// unit normals and areas, the unique edges with the triangles that share them, the
// triangles around each vertex, the bounding box, closedness and the enclosed volume.
//
// Orientation convention for drum meshes: every triangle is wound counter-clockwise seen
// from the drum interior (where the charge is), so its normal (b−a)×(c−a) points INTO the
// interior. A closed drum mesh then has a negative signed volume (see signed_volume()).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// Axis-aligned bounding box; an empty box has min > max.
struct Aabb {
  Vec3 min{1e300, 1e300, 1e300};
  Vec3 max{-1e300, -1e300, -1e300};

  void expand(const Vec3& p);
  bool empty() const { return min.x > max.x; }
  Vec3 extent() const { return empty() ? Vec3{} : max - min; }
  /// Closed-interval overlap test (touching boxes overlap).
  bool overlaps(const Aabb& o) const {
    return min.x <= o.max.x && o.min.x <= max.x && min.y <= o.max.y && o.min.y <= max.y &&
           min.z <= o.max.z && o.min.z <= max.z;
  }
};

class TriangleMesh {
 public:
  using Triangle = std::array<std::uint32_t, 3>;
  /// An undirected edge, v0 < v1.
  struct Edge {
    std::uint32_t v0 = 0;
    std::uint32_t v1 = 0;
  };

  TriangleMesh() = default;
  /// Builds normals and adjacency. Throws InputError when a triangle references a vertex
  /// index out of range (the message names `source`).
  TriangleMesh(std::vector<Vec3> vertices, std::vector<Triangle> triangles,
               std::string_view source = "mesh");

  std::size_t num_vertices() const { return vertices_.size(); }
  std::size_t num_triangles() const { return triangles_.size(); }
  std::size_t num_edges() const { return edges_.size(); }
  bool empty() const { return triangles_.empty(); }

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  const Vec3& vertex(std::size_t v) const { return vertices_[v]; }
  const Triangle& triangle(std::size_t t) const { return triangles_[t]; }
  /// The three corners of triangle t.
  std::array<Vec3, 3> corners(std::size_t t) const;
  /// Unit normal (b−a)×(c−a)/|…|; the zero vector for a zero-area triangle.
  const Vec3& normal(std::size_t t) const { return normals_[t]; }
  double area(std::size_t t) const { return areas_[t]; }
  Aabb triangle_bounds(std::size_t t) const;

  const std::vector<Edge>& edges() const { return edges_; }
  /// Edge ids of triangle t: edge k joins corner k and corner (k+1) mod 3.
  const std::array<std::uint32_t, 3>& triangle_edges(std::size_t t) const {
    return triangle_edges_[t];
  }
  /// Triangles sharing edge e (two on a closed manifold mesh).
  std::vector<std::uint32_t> edge_triangles(std::size_t e) const;
  std::size_t edge_triangle_count(std::size_t e) const {
    return edge_tri_offset_[e + 1] - edge_tri_offset_[e];
  }
  /// Triangles around vertex v, ascending.
  std::vector<std::uint32_t> vertex_triangles(std::size_t v) const;

  const Aabb& bounds() const { return bounds_; }
  /// Every edge is shared by exactly two triangles (watertight, manifold at edges).
  bool is_closed() const;
  /// Number of edges shared by exactly one triangle (the holes' rims).
  std::size_t boundary_edge_count() const;
  /// Number of edges shared by three or more triangles.
  std::size_t non_manifold_edge_count() const;
  /// Every edge shared by two triangles is traversed in opposite directions by them.
  bool is_consistently_oriented() const;
  /// (1/6) Σ a·(b×c) over triangles (divergence theorem): the enclosed volume for a closed
  /// mesh with outward normals, minus the volume for inward (drum) normals.
  double signed_volume() const;
  double total_area() const;

 private:
  void build();

  std::vector<Vec3> vertices_;
  std::vector<Triangle> triangles_;
  std::vector<Vec3> normals_;
  std::vector<double> areas_;
  std::vector<Edge> edges_;
  std::vector<std::array<std::uint32_t, 3>> triangle_edges_;
  std::vector<std::size_t> edge_tri_offset_;    // CSR: edge → triangles
  std::vector<std::uint32_t> edge_tri_;         //
  std::vector<std::size_t> vertex_tri_offset_;  // CSR: vertex → triangles
  std::vector<std::uint32_t> vertex_tri_;       //
  Aabb bounds_;
};

/// Limits applied to meshes read from files (untrusted input).
struct MeshLimits {
  double min_extent_m = 1e-3;   ///< largest bounding-box side must be at least this
  double max_extent_m = 100.0;  ///< and at most this
  /// `[drum.mesh] max_triangles`: at most kMaxTrianglesCeiling.
  std::size_t max_triangles = 5'000'000;
  static constexpr std::size_t kMaxTrianglesCeiling = 50'000'000;
  bool require_closed = true;  ///< every edge shared by exactly two triangles
  /// A triangle is degenerate when its area is below this × (largest bounding-box side)².
  double degenerate_area_rel = 1e-14;
};

/// Checks a mesh against the limits and throws InputError naming `source` and the first
/// problem found, in this order: no triangles, too many triangles, non-finite coordinate,
/// absurd size, degenerate (zero-area) triangle, duplicate triangle, open shell (boundary
/// or non-manifold edges), inconsistent orientation (closed meshes only).
void validate_mesh(const TriangleMesh& mesh, const MeshLimits& limits, std::string_view source);

/// A copy of the mesh with every triangle's winding reversed (normals flipped).
TriangleMesh flipped(const TriangleMesh& mesh);

/// Area-weighted mean of n·(−r⊥)/|r⊥| where r⊥ is the triangle centroid's offset from the
/// z axis: close to +1 when normals face the axis (drum interior), −1 when they face away.
/// Only shell-like triangles (normal not parallel to z) count.
double axis_facing_score(const TriangleMesh& mesh);

}  // namespace sagmill::dem
