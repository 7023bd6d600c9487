#pragma once
// The rotating drum mesh as an engine wall (sagmill::dem::Wall).
//
// The mesh, its BVH and its features live in the drum's own frame and never change; the
// drum turns by θ(t) of the drum's DrumMotion, which the wall reads (it never advances it:
// the motion's owner does, before the engine poses the walls).
// At a neighbour-list rebuild (using the motion's present pose) the wall makes sure that
// every sphere i has a cache: the triangles within reach_i of a centre c0_i (drum frame).
// find_contacts(i, c, r) maps c to the drum frame (c_d) and uses the cache while
//     r + |c_d − c0_i| ≤ reach_i,
// which is exactly the condition under which every triangle touching the sphere is in the
// cache (triangle inequality). Between two rebuilds a centre moves in the drum frame by at
// most B = skin + rotation_allowance: ≤ skin/2 of its own (the engine's rebuild rule) and
// ≤ skin/2 + allowance from the drum's rotation (|Δθ|·ρ, bounded by needs_rebuild()). A
// rebuild therefore keeps sphere i's cache when radius_i + |c_d − c0_i| + B ≤ reach_i (it
// stays valid through the next interval) and queries a new one otherwise, with
//     reach_i = radius_i + B + persistence
// (or, when no triangle lies that close, the distance field's lower bound of the distance
// to the mesh, if larger: an empty cache that lasts until the sphere comes near). Spheres
// riding on the shell hardly move in the drum frame, and interior spheres are far from it,
// so most caches survive many rebuilds. When the condition fails anyway (no rebuild yet)
// find_contacts queries the BVH directly for that sphere — slower, never wrong — and counts
// it in stale_queries(). The contacts do not depend on which valid cache is used.
//
// Contacts come back in the world frame: point and normal rotated back, wall velocity
// ω ẑ × r at the contact point, feature id from MeshFeatures (mesh_contact.hpp).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sagmill/dem/drum/drum_motion.hpp"
#include "sagmill/dem/drum/mesh_bvh.hpp"
#include "sagmill/dem/drum/mesh_contact.hpp"
#include "sagmill/dem/drum/triangle_mesh.hpp"
#include "sagmill/dem/engine/wall.hpp"

namespace sagmill::dem {

struct MeshDrumWallOptions {
  /// Extra reach of the candidate cache for the drum's rotation between rebuilds (m);
  /// negative: use the skin passed to rebuild().
  double rotation_allowance_m = -1.0;
  /// How far a sphere may move in the drum frame before its cache is queried anew (m),
  /// beyond the motion of one rebuild interval; negative: a quarter of the skin. Larger
  /// caches last longer but hold more triangles (default drum, callgrind, instructions per
  /// particle-step: with whole-cache tests 0, ⅛, ¼, 1 skin → 1299, 1248, 1252, 1330; with the
  /// nearest-first caches and a wide ball one skin wider, ⅛, ¼, ½ → 1264, 1260, 1271 for the
  /// whole run of 200 steps including the restore).
  double persistence_m = -1.0;
  /// Coplanarity tolerance for merging triangles into flat patches (rad).
  double coplanar_tolerance_rad = 1e-6;
  /// Facet creases flatter than this are one smooth surface (rad); see mesh_contact.hpp.
  double smooth_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;
};

class MeshDrumWall : public Wall {
 public:
  /// `motion`: the drum's rotation (InputError when null), read at every call.
  MeshDrumWall(TriangleMesh mesh, std::shared_ptr<const DrumMotion> motion, int material,
               MeshDrumWallOptions options = {});
  ~MeshDrumWall() override;

  int material() const override { return material_; }
  /// Notes the engine time of the pose (for the checkpoint); the pose is the motion's.
  void set_time(double t) override { pose_time_ = t; }
  void rebuild(std::size_t n, const double* x, const double* y, const double* z,
               const double* radius, double skin) override;
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  /// Pose and candidate cache (checkpoints; the distances to the nearest cached triangles
  /// are recomputed from the cache). The pose is written as before the DrumMotion (mode
  /// "driven", the engine time of the last set_time, θ and ω of the motion) and only read
  /// back: the motion's owner restores the motion.
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;
  /// InputError unless `bytes` hold a pose of finite numbers and a cache whose offsets rise
  /// from 0 to its id count, whose ids name triangles of this mesh (each once per sphere) and
  /// whose centres (near the mesh), reaches and distances are finite.
  void check_state(const std::string& bytes) const override;

  const TriangleMesh& mesh() const { return *mesh_; }
  const MeshFeatures& features() const { return *features_; }
  const MeshBvh& bvh() const { return *bvh_; }
  /// The drum's rotation (its owner advances it and sets a driven speed).
  const DrumMotion& motion() const { return *motion_; }

  /// Cached candidate ids of sphere i (drum frame) since the last rebuild, ascending.
  std::vector<std::uint32_t> cached_candidates(std::size_t i) const;
  /// find_contacts calls since the last rebuild that could not use the cache.
  std::size_t stale_queries() const { return stale_.load(std::memory_order_relaxed); }
  /// True when the drum has turned so far since the last rebuild that a sphere (at most
  /// skin/2 beyond the largest cached distance from the axis) may have left its cache reach.
  /// The engine checks it every step and rebuilds, so every cache stays valid.
  bool needs_rebuild() const override;
  /// Marks the spheres whose cache holds a triangle: with the engine's rebuild rule and
  /// needs_rebuild() every other sphere's cache stays valid and empty until the next
  /// rebuild, so it cannot touch the mesh and the engine need not ask.
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override;
  /// Moves the per-sphere caches with their spheres when the engine reorders them.
  void reorder(const std::vector<std::uint32_t>& order) override;
  /// Caches kept (not queried anew) at the last rebuild.
  std::size_t kept_caches() const { return kept_; }

 private:
  std::unique_ptr<TriangleMesh> mesh_;  // stable address for features_
  std::unique_ptr<MeshFeatures> features_;
  std::unique_ptr<MeshBvh> bvh_;
  std::shared_ptr<const DrumMotion> motion_;
  double pose_time_ = 0.0;  // engine time of the last set_time (checkpoint only)
  int material_;
  MeshDrumWallOptions options_;

  // Cache (CSR), built by rebuild(). A sphere's ids are in the order of their distance
  // from its centre0_ (dist_, rounded down to float), nearest first, so that find_contacts
  // stops at the first triangle out of reach instead of testing the whole cache.
  std::vector<std::size_t> offset_;
  std::vector<std::uint32_t> ids_;
  std::vector<float> dist_;
  std::vector<Vec3> centre0_;
  std::vector<double> reach_;            // see the header comment
  std::vector<std::size_t> old_offset_;  // the previous cache, during rebuild()
  std::vector<std::uint32_t> old_ids_;
  std::vector<float> old_dist_;
  // Rebuild scratch, one per block of spheres, each on its own cache line: threads fill
  // neighbouring blocks at once, and every append writes the vectors' end pointers.
  struct alignas(64) BlockCache {
    std::vector<std::uint32_t> ids;
    std::vector<float> dist;
  };
  std::vector<BlockCache> block_;
  // A checkpoint's pose and cache, read and checked (check_state), then moved in.
  struct SavedCache;
  SavedCache read_state(const std::string& bytes) const;
  // Orders a sphere's fresh cache by distance (ties by id) and appends it.
  static void append_by_distance(const std::vector<std::uint32_t>& ids,
                                 const std::vector<double>& dist,
                                 std::vector<std::uint32_t>& out_ids, std::vector<float>& out_dist);
  // Rebuild accelerator, one per sphere index: `ids` are all triangles within `radius` of
  // `centre` (drum frame), from a query one skin wider than the cache. While a sphere's
  // new cache ball lies inside it, rebuild() filters these ids instead of walking the BVH.
  // A purely geometric fact about this wall's own mesh, so nothing a checkpoint restores
  // into the cache (nor a reordering of the spheres) can make it wrong.
  struct WideBall {
    Vec3 centre;
    double radius = 0.0;
    std::vector<std::uint32_t> ids;
  };
  std::vector<WideBall> wide_;
  double skin_ = 0.0;
  double allowance_ = 0.0;
  double theta_at_rebuild_ = 0.0;
  double max_rho_ = 0.0;
  std::size_t kept_ = 0;
  mutable std::atomic<std::size_t> stale_{0};
};

}  // namespace sagmill::dem
