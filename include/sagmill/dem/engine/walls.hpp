#pragma once
// Analytic walls for tests and lifter-less drums: an infinite plane, the inside of an
// axis-aligned box, and the inner side of a cylindrical shell about the z axis that may
// rotate (wall velocity ω ẑ × r).
#include <functional>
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

/// The inner side of the shell r = radius about the z axis, for z in [z_min, z_max]
/// (unbounded by default). Turns at ω(t) about +z: set it with set_angular_velocity
/// between steps, or give a function of time that set_time evaluates each step.
class CylinderWall : public Wall {
 public:
  CylinderWall(double radius, int material, double z_min = -1e300, double z_max = 1e300);
  int material() const override { return material_; }
  void set_time(double t) override;
  void find_contacts(std::size_t i, const Vec3& centre, double radius,
                     std::vector<WallContact>& out) const override;
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override;

  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;

  void set_angular_velocity(double omega_rad_s) { omega_ = omega_rad_s; }
  void set_angular_velocity_function(std::function<double(double)> omega_of_t) {
    omega_of_t_ = std::move(omega_of_t);
  }
  double angular_velocity() const { return omega_; }
  double radius() const { return radius_; }

 private:
  double radius_;
  int material_;
  double z_min_, z_max_;
  double omega_ = 0.0;
  std::function<double(double)> omega_of_t_;
};

}  // namespace sagmill::dem
