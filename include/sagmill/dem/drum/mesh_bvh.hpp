#pragma once
// Bounding-volume hierarchy over a triangle mesh (in the drum's own frame), built by
// Bullet (btOptimizedBvh, quantized 16-bit node boxes) and queried with an axis-aligned
// box or a sphere.
//
// Thread safety: query_aabb() and candidates() are const and safe to call from many
// threads at once (e.g. inside an OpenMP loop). They walk Bullet's node array with a
// private copy of Bullet's stackless traversal, because Bullet's own
// btQuantizedBvh::reportAabbOverlappingNodex() — although const and free of per-tree
// state — ends every walk with a store to the file-scope global `maxIterations`
// (btQuantizedBvh.cpp, walkStacklessQuantizedTree and siblings:
// `if (maxIterations < walkIterations) maxIterations = walkIterations;`), an unsynchronised
// read-modify-write, i.e. a data race when two threads query. See docs/drum.md.
// query_aabb_bullet() uses Bullet's own walk and is for single-threaded cross-checks only.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

class MeshBvh {
 public:
  /// Bullet's limit: a quantized leaf stores the triangle index in 21 bits.
  static constexpr std::size_t kMaxTrianglesPerTree = (std::size_t{1} << 21) - 1;

  /// Builds the tree. Meshes above `max_triangles_per_tree` (at most Bullet's 2^21 − 1) are
  /// split into several trees. Throws InputError for an empty mesh.
  explicit MeshBvh(const TriangleMesh& mesh,
                   std::size_t max_triangles_per_tree = kMaxTrianglesPerTree);
  ~MeshBvh();
  MeshBvh(MeshBvh&&) noexcept;
  MeshBvh& operator=(MeshBvh&&) noexcept;
  MeshBvh(const MeshBvh&) = delete;
  MeshBvh& operator=(const MeshBvh&) = delete;

  std::size_t num_triangles() const;
  /// Number of Bullet trees (1 unless the mesh exceeds 2^21 − 1 triangles).
  std::size_t num_trees() const;

  /// Replaces `out` with the ids of the triangles whose exact bounding box overlaps `box`
  /// (closed intervals), ascending. Bullet's quantized tree gives a conservative superset;
  /// it is filtered against the exact triangle boxes. Thread-safe.
  void query_aabb(const Aabb& box, std::vector<std::uint32_t>& out) const;

  /// The same set through Bullet's own btQuantizedBvh::reportAabbOverlappingNodex. NOT
  /// thread-safe (see above); for tests that cross-check the private traversal.
  void query_aabb_bullet(const Aabb& box, std::vector<std::uint32_t>& out) const;

  /// Replaces `out` with the ids of the triangles within `radius + skin` of `centre`
  /// (exact point–triangle distance), ascending: the candidates a sphere can touch while
  /// its centre stays within `skin` of `centre`. Thread-safe.
  void candidates(const Vec3& centre, double radius, double skin,
                  std::vector<std::uint32_t>& out) const;

  /// candidates(centre, radius, skin) restricted to `from` (ascending, unique), which must
  /// hold every triangle within radius + skin of centre (e.g. the candidates of a larger
  /// sphere that contains this one): the same ids in the same order, without a tree walk.
  /// With `distances`, also the exact distance from centre to each of them (same order).
  void filter_candidates(const Vec3& centre, double radius, double skin, const std::uint32_t* from,
                         std::size_t n_from, std::vector<std::uint32_t>& out,
                         std::vector<double>* distances = nullptr) const;

  /// A lower bound of the distance from p to the mesh, from a coarse distance field built
  /// with the tree (about 2^21 cells over the mesh's box; 0 outside it, at most 6 cells).
  /// candidates() skips the tree walk when the bound exceeds radius + skin. Thread-safe.
  double distance_lower_bound(const Vec3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sagmill::dem
