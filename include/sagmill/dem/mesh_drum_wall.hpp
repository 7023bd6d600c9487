#pragma once
// The rotating drum mesh as an engine wall (sagmill::dem::Wall).
//
// The mesh, its BVH and its features live in the drum's own frame and never change; the
// drum turns by θ(t) (RotatingFrame). Per step: set_time(t) updates θ and ω.
// At a neighbour-list rebuild (using the pose of the last set_time) the wall caches, per
// sphere i, the triangles within
//     radius_i + skin + rotation_allowance
// of the sphere's centre in the drum frame, c0_i. find_contacts(i, c, r) maps c to the drum
// frame (c_d) and uses the cache while
//     r + |c_d − c0_i| ≤ radius_i + skin + rotation_allowance,
// which is exactly the condition under which every triangle touching the sphere is in the
// cache (triangle inequality). |c_d − c0_i| grows both with the sphere's own motion (≤ skin/2
// under the engine's rebuild rule) and with the drum's rotation since the rebuild (≤ |Δθ|·ρ at
// distance ρ from the axis, ≈ ω·Δt·R at the shell), so the default allowance = skin lets the
// drum turn by about 1.5·skin at the shell between rebuilds. When the condition fails (the
// drum turned further, or no rebuild happened yet) find_contacts queries the BVH directly for
// that sphere — slower, never wrong — and counts it in stale_queries(); the engine may read
// needs_rebuild() to rebuild early.
//
// Contacts come back in the world frame: point and normal rotated back, wall velocity
// ω ẑ × r at the contact point, feature id from MeshFeatures (mesh_contact.hpp).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "sagmill/dem/drum_motion.hpp"
#include "sagmill/dem/mesh_bvh.hpp"
#include "sagmill/dem/mesh_contact.hpp"
#include "sagmill/dem/triangle_mesh.hpp"
#include "sagmill/dem/wall.hpp"

namespace sagmill::dem {

struct MeshDrumWallOptions {
  /// Extra reach of the candidate cache for the drum's rotation between rebuilds (m);
  /// negative: use the skin passed to rebuild().
  double rotation_allowance_m = -1.0;
  /// Coplanarity tolerance for merging triangles into flat patches (rad).
  double coplanar_tolerance_rad = 1e-6;
  /// Facet creases flatter than this are one smooth surface (rad); see mesh_contact.hpp.
  double smooth_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;
};

class MeshDrumWall : public Wall {
 public:
  MeshDrumWall(TriangleMesh mesh, RotatingFrame motion, int material,
               MeshDrumWallOptions options = {});
  ~MeshDrumWall() override;

  int material() const override { return material_; }
  void set_time(double t) override;
  void rebuild(std::size_t n, const double* x, const double* y, const double* z,
               const double* radius, double skin) override;
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  /// Pose and candidate cache (checkpoints; defined in simulation_checkpoint.cpp).
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;

  const TriangleMesh& mesh() const { return *mesh_; }
  const MeshFeatures& features() const { return *features_; }
  const MeshBvh& bvh() const { return *bvh_; }
  /// The drum's rotation; in driven mode a controller calls motion().set_omega().
  RotatingFrame& motion() { return motion_; }
  const RotatingFrame& motion() const { return motion_; }

  /// Cached candidate ids of sphere i (drum frame) since the last rebuild.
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

 private:
  std::unique_ptr<TriangleMesh> mesh_;  // stable address for features_
  std::unique_ptr<MeshFeatures> features_;
  std::unique_ptr<MeshBvh> bvh_;
  RotatingFrame motion_;
  int material_;
  MeshDrumWallOptions options_;

  // Cache (CSR), built by rebuild().
  std::vector<std::size_t> offset_;
  std::vector<std::uint32_t> ids_;
  std::vector<Vec3> centre0_;
  std::vector<double> reach_;                          // radius + skin + allowance
  std::vector<std::vector<std::uint32_t>> block_ids_;  // rebuild scratch, one per block
  // Rebuild accelerator, one per sphere index: `ids` are all triangles within `radius` of
  // `centre` (drum frame), from a query half a skin wider than the cache. While a sphere's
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
  mutable std::atomic<std::size_t> stale_{0};
};

}  // namespace sagmill::dem
