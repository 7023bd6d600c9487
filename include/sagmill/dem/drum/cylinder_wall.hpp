#pragma once
// The analytic drum without lifters: the inner side of a cylindrical shell about the z axis
// (CylinderWall) and its flat end plates (EndPlate). Both turn with the drum's DrumMotion,
// which they only read: wall velocity ω ẑ × r at the contact point, angular velocity ω ẑ.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sagmill/dem/drum/drum_motion.hpp"
#include "sagmill/dem/engine/wall.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// The inner side of the shell r = radius about the z axis, for z in [z_min, z_max]
/// (unbounded by default), turning with `motion` (InputError when null). A drum at rest:
/// std::make_shared<DrumMotion>().
class CylinderWall : public Wall {
 public:
  CylinderWall(double radius, int material, std::shared_ptr<const DrumMotion> motion,
               double z_min = -1e300, double z_max = 1e300);
  int material() const override { return material_; }
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override;

  /// Checkpoints: ω at the save, as the wall's own ω was written before the DrumMotion
  /// (the same bytes); the motion's owner restores the motion, so restore_state only reads
  /// the field.
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;
  /// InputError unless `bytes` are one ω, finite.
  void check_state(const std::string& bytes) const override;

  const DrumMotion& motion() const { return *motion_; }
  double radius() const { return radius_; }

 private:
  double radius_;
  int material_;
  double z_min_, z_max_;
  std::shared_ptr<const DrumMotion> motion_;
};

/// A flat end plate of the drum: the plane z = z0 with normal (0, 0, normal_z) into the
/// drum (+1 at the z = 0 end, −1 at z = L), where a sphere centre is within `radius` of
/// the axis; turning with `motion` (InputError when null). No state of its own.
class EndPlate : public Wall {
 public:
  EndPlate(double z0, double normal_z, double radius, int material,
           std::shared_ptr<const DrumMotion> motion);
  int material() const override { return material_; }
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override;

  const DrumMotion& motion() const { return *motion_; }

 private:
  double z0_, nz_, radius_;
  int material_;
  std::shared_ptr<const DrumMotion> motion_;
};

}  // namespace sagmill::dem
