#pragma once
// The interface between the DEM engine and whatever its spheres collide with that is
// not another sphere: analytic walls (plane, box, cylinder) and the drum mesh.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// One contact between a sphere and a wall, in the world frame.
struct WallContact {
  Vec3 point;                  ///< contact point on the wall surface
  Vec3 normal;                 ///< unit normal from the wall toward the sphere centre
  double overlap = 0.0;        ///< penetration depth (m), > 0
  Vec3 wall_velocity;          ///< velocity of the wall surface at `point`
  Vec3 wall_angular_velocity;  ///< the wall's angular velocity (rolling resistance acts
                               ///< on the sphere's spin relative to it)
  std::uint64_t feature = 0;   ///< stable id of the feature touched (face, edge, vertex),
                               ///< the key of the contact's tangential history
};

class Wall {
 public:
  virtual ~Wall() = default;
  /// Material id of the wall surface (index into the engine's material table).
  virtual int material() const = 0;
  /// Moves the wall to its pose at time t (s); called once per step before forces.
  virtual void set_time(double /*t*/) {}
  /// Called at every neighbour-list rebuild with all sphere centres and radii; a wall may
  /// cache, per sphere, the features within `skin` so that find_contacts is cheap.
  virtual void rebuild(std::size_t /*n*/, const double* /*x*/, const double* /*y*/,
                       const double* /*z*/, const double* /*radius*/, double /*skin*/) {}
  /// Called before rebuild() when the engine has permuted its spheres: the sphere now at
  /// index k was at index order[k]. A wall with per-sphere state moves it along.
  virtual void reorder(const std::vector<std::uint32_t>& /*order*/) {}
  /// True when the wall's own motion since the last rebuild() may have carried a sphere
  /// outside what rebuild() cached or mark_reachable() promised; the engine then rebuilds
  /// before the next force pass. Checked once per step, after set_time.
  virtual bool needs_rebuild() const { return false; }
  /// Called right after rebuild() with the same centres: sets reach[i] = 1 for every
  /// sphere that may touch this wall before the next rebuild, given that no centre moves
  /// more than skin/2 from where it is now and that needs_rebuild() covers the wall's own
  /// motion; leaves the other entries alone. The engine calls find_contacts only for the
  /// spheres marked, which spares most of a charge's interior a call per wall and step.
  /// The default marks every sphere (always correct).
  virtual void mark_reachable(std::size_t n, const double* /*x*/, const double* /*y*/,
                              const double* /*z*/, const double* /*radius*/, double /*skin*/,
                              std::uint8_t* reach) const {
    for (std::size_t i = 0; i < n; ++i)
      reach[i] = 1;
  }
  /// Appends the contacts of sphere i (centre, radius) to `out`, each physical contact
  /// exactly once. Must be safe to call concurrently for distinct i.
  virtual void find_contacts(std::size_t i, const Vec3& centre, double radius,
                             std::vector<WallContact>& out) const = 0;
  /// Checkpoints: the wall's mutable state (pose, caches) as bytes, and its restoration
  /// into a wall constructed the same way. Walls without state keep the defaults.
  virtual std::string save_state() const { return {}; }
  virtual void restore_state(const std::string& /*bytes*/) {}
  /// Checks bytes for restore_state as untrusted input (a checkpoint) without changing the
  /// wall: InputError saying which field is wrong, its value and the bound (the engine adds
  /// the file and the section). The engine checks every wall's bytes before it restores
  /// anything, so that a refused checkpoint leaves the walls as they were; restore_state of
  /// bytes that passed must not throw.
  virtual void check_state(const std::string& /*bytes*/) const {}
};

}  // namespace sagmill::dem
