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
  Vec3 point;                 ///< contact point on the wall surface
  Vec3 normal;                ///< unit normal from the wall toward the sphere centre
  double overlap = 0.0;       ///< penetration depth (m), > 0
  Vec3 wall_velocity;         ///< velocity of the wall surface at `point`
  std::uint64_t feature = 0;  ///< stable id of the feature touched (face, edge, vertex),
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
  /// Appends the contacts of sphere i (centre, radius) to `out`, each physical contact
  /// exactly once. Must be safe to call concurrently for distinct i.
  virtual void find_contacts(std::size_t i, const Vec3& centre, double radius,
                             std::vector<WallContact>& out) const = 0;
  /// Checkpoints: the wall's mutable state (pose, caches) as bytes, and its restoration
  /// into a wall constructed the same way. Walls without state keep the defaults.
  virtual std::string save_state() const { return {}; }
  virtual void restore_state(const std::string& /*bytes*/) {}
};

}  // namespace sagmill::dem
