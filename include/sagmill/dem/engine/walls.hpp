#pragma once
// Generic analytic walls: an infinite plane and the inside of an axis-aligned box. (The
// drum's walls, which turn with its DrumMotion, are in drum/: CylinderWall and EndPlate in
// cylinder_wall.hpp, MeshDrumWall in mesh_drum_wall.hpp.)
#include <vector>

#include "sagmill/dem/engine/wall.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// The half-space boundary through `point` with unit `normal` pointing into the space
/// the spheres live in. Moves rigidly with `velocity` (its pose is fixed: the velocity
/// only enters the contact, as for a conveyor belt).
class PlaneWall : public Wall {
 public:
  PlaneWall(const Vec3& point, const Vec3& normal, int material, const Vec3& velocity = {});
  int material() const override { return material_; }
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override;

 private:
  Vec3 point_, normal_, velocity_;
  int material_;
};

/// The inside of the box [lo, hi]: six planes, features 0..5 = -x, +x, -y, +y, -z, +z.
class BoxWall : public Wall {
 public:
  BoxWall(const Vec3& lo, const Vec3& hi, int material);
  int material() const override { return material_; }
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override;

 private:
  Vec3 lo_, hi_;
  int material_;
};

}  // namespace sagmill::dem
