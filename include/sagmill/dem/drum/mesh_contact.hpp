#pragma once
// Exact sphere–triangle-mesh contact, each physical contact reported once.
//
// 1. closest_point_on_triangle(): Ericson, "Real-Time Collision Detection" (2005) §5.1.5,
//    with the Voronoi region of the result (face, edge k, vertex k).
// 2. MeshFeatures: the mesh's "physical" features. Edge-connected coplanar triangles form
//    one planar patch; edges between two patches form one crease line per patch pair; a
//    vertex touching three or more patches is a corner. A vertex inside a patch belongs to
//    the patch, a vertex on a straight crease to the crease; an edge inside a patch to the
//    patch.
// 3. Smooth groups: patches joined by creases flatter than `smooth_angle_rad` (default 10°:
//    the 1.5° creases between the facets of a polygonal shell, not the ≥ 60° lifter edges) form
//    one smooth surface, which stands for the curved surface the facets approximate.
// 4. sphere_mesh_contacts(): for a sphere and candidate triangles, per candidate the closest
//    point and its feature; then (rule, see docs/drum.md "Counting each contact once"):
//      a. a point reached through a flat edge/vertex of a patch counts only if it is the
//         foot of the perpendicular on the patch plane (else a coplanar neighbour holds the
//         true minimum); a patch contact is the analytic plane contact of the patch;
//      b. contacts are grouped by feature; each group keeps its closest member;
//      c. a crease contact is dropped when one of its two patches has a contact; a corner
//         contact is dropped when an incident patch or crease has one;
//      d. the contacts left on one smooth group merge into one: overlap = the largest,
//         normal = overlap-weighted mean (continuous as a sphere rolls over a facet crease).
//    Sharp concave creases (lifter foot on the shell) keep both face contacts: both are real.
//
// Feature ids (WallContact::feature): kind in the top two bits, index below:
//    smooth group / patch → index of its lowest triangle (so face f → f when f has no
//              coplanar or smooth neighbour), kind 0;
//    crease  → (1 << 62) | lowest edge id of the crease (sharp creases only);
//    corner  → (2 << 62) | vertex id (sharp corners only).
// They are stable for a given mesh, so the engine can key tangential history on them; a
// sphere sliding across a flat region made of many triangles, or rolling along a faceted
// shell, keeps one feature id.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/dem/engine/wall.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// Voronoi region of a triangle's closest point.
enum class TriangleRegion : std::uint8_t { face, edge0, edge1, edge2, vertex0, vertex1, vertex2 };

struct ClosestPoint {
  Vec3 point;
  TriangleRegion region = TriangleRegion::face;
};

/// Closest point of triangle (a, b, c) to p; edge k joins corner k and corner (k+1) mod 3.
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

enum class FeatureKind : std::uint8_t { patch = 0, crease = 1, corner = 2 };

constexpr std::uint64_t make_feature_id(FeatureKind kind, std::uint64_t index) {
  return (static_cast<std::uint64_t>(kind) << 62) | index;
}
constexpr FeatureKind feature_kind(std::uint64_t id) {
  return static_cast<FeatureKind>(id >> 62);
}
constexpr std::uint64_t feature_index(std::uint64_t id) {
  return id & ((1ull << 62) - 1);
}

class MeshFeatures {
 public:
  /// `coplanar_tolerance_rad`: two edge-neighbours are coplanar when their normals differ by
  /// less than this angle (measured against the patch's first triangle, so no drift).
  /// `smooth_angle_rad`: patches whose normals differ by less than this across a crease
  /// belong to one smooth group (0: none). The mesh must outlive the features.
  explicit MeshFeatures(const TriangleMesh& mesh, double coplanar_tolerance_rad = 1e-6,
                        double smooth_angle_rad = 10.0 * 3.14159265358979323846 / 180.0);

  const TriangleMesh& mesh() const { return *mesh_; }
  /// Feature id of the patch that holds triangle t.
  std::uint64_t patch_of(std::size_t t) const { return tri_patch_[t]; }
  /// Feature id of the smooth group that holds triangle t (its patch when not smoothed).
  std::uint64_t group_of(std::size_t t) const { return tri_group_[t]; }
  std::size_t num_groups() const { return num_groups_; }
  /// Smooth group of a feature id (patch, crease or corner), or ~0 when it is a sharp
  /// crease or corner between groups.
  std::uint64_t group_of_feature(std::uint64_t feature) const;
  double smooth_angle() const { return smooth_angle_; }
  std::uint64_t edge_feature(std::size_t e) const { return edge_feature_[e]; }
  std::uint64_t vertex_feature(std::size_t v) const { return vertex_feature_[v]; }
  std::size_t num_patches() const { return num_patches_; }
  std::size_t num_creases() const { return num_creases_; }
  std::size_t num_corners() const { return num_corners_; }
  /// Plane of triangle t's patch: unit normal and a point on it.
  const Vec3& patch_normal(std::size_t t) const { return plane_normal_[t]; }
  const Vec3& patch_point(std::size_t t) const { return plane_point_[t]; }
  /// Unit direction of the crease line of an edge (meaningful for crease edges).
  Vec3 edge_direction(std::size_t e) const;
  /// Patches on either side of a crease edge (the second is ~0 for a boundary edge).
  std::uint64_t crease_patch(std::size_t e, int side) const { return crease_patches_[e][side]; }
  /// Patches and creases meeting at a corner vertex v.
  std::vector<std::uint64_t> corner_neighbours(std::size_t v) const;
  /// Absolute length tolerance used by the contact rule: 1e-9 × the mesh's size (m).
  double length_tolerance() const { return tol_; }
  /// cos of the largest normal difference merged into one smooth-group contact:
  /// cos(min(3 × smooth_angle, 1.5 rad)).
  double merge_cos() const { return cos_merge_; }
  /// Largest |n_t − n_patch| over the triangles (0 for exactly planar patches; of the order
  /// of the coplanar tolerance otherwise).
  double patch_deviation() const { return patch_deviation_; }

  /// A triangle's own plane, packed for the contact rule's first test (the signed distance
  /// (c − point)·normal of a centre): `point` is the triangle's first corner and `normal`
  /// its unit normal (TriangleMesh::normal), copied bit for bit. One 64-byte line each.
  struct alignas(64) TrianglePlane {
    Vec3 point;
    Vec3 normal;
  };
  /// Planes of all triangles, indexed by triangle id.
  const TrianglePlane* triangle_planes() const { return planes_.data(); }
  /// A triangle's edge lines in its plane: unit inward normals `inward[k]` of edge k (corner
  /// k → k+1) and offsets, so that (c·inward[k] − offset[k]) is the signed distance of c's
  /// foot from the edge line, ≥ 0 inside. All zero for a degenerate triangle.
  struct TriangleEdges {
    Vec3 inward[3];
    double offset[3];
  };
  const TriangleEdges* triangle_edges() const { return edges_.data(); }

 private:
  // The constructor's steps, in order; each reads what the ones before it built.
  void build_triangle_planes();
  void find_patches(double cos_tol);
  void classify_edges(double cos_tol);
  void classify_vertices();
  void merge_smooth_groups();

  const TriangleMesh* mesh_;
  std::vector<std::uint64_t> tri_patch_;
  std::vector<std::uint64_t> tri_group_;
  std::vector<std::uint64_t> edge_group_;    // crease edges inside one group, else ~0
  std::vector<std::uint64_t> vertex_group_;  // corners inside one group, else ~0
  std::vector<Vec3> plane_normal_;
  std::vector<Vec3> plane_point_;
  std::vector<TrianglePlane> planes_;
  std::vector<TriangleEdges> edges_;
  std::vector<std::uint64_t> edge_feature_;
  std::vector<std::array<std::uint64_t, 2>> crease_patches_;
  std::vector<std::uint64_t> vertex_feature_;
  std::vector<std::size_t> corner_offset_;
  std::vector<std::uint64_t> corner_nb_;
  std::vector<std::uint32_t> corner_slot_;  // vertex → index into corner_offset_
  std::size_t num_patches_ = 0;
  std::size_t num_creases_ = 0;
  std::size_t num_corners_ = 0;
  std::size_t num_groups_ = 0;
  double smooth_angle_ = 0.0;
  double cos_merge_ = 1.0;
  double patch_deviation_ = 0.0;
  double tol_ = 0.0;
};

/// Appends the contacts of the sphere (centre, radius), in the mesh's frame, with the
/// candidate triangles `candidates` (any order; duplicates allowed). Each physical contact
/// once, in ascending feature order; wall_velocity is left zero. Thread-safe (const).
void sphere_mesh_contacts(const MeshFeatures& features, const std::uint32_t* candidates,
                          std::size_t n_candidates, const Vec3& centre, double radius,
                          std::vector<WallContact>& out);

}  // namespace sagmill::dem
