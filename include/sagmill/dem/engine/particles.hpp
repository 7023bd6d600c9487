#pragma once
// Particle state as structure-of-arrays: each quantity contiguous, so the force loop
// streams through memory and the integrator vectorises.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

struct ParticleData {
  std::vector<double> x, y, z;     ///< position (m)
  std::vector<double> vx, vy, vz;  ///< velocity (m/s)
  std::vector<double> wx, wy, wz;  ///< angular velocity (rad/s)
  std::vector<double> fx, fy, fz;  ///< force (N)
  std::vector<double> tx, ty, tz;  ///< torque about the centre (N m)
  std::vector<double> radius;      ///< m
  std::vector<double> mass;        ///< kg
  std::vector<double> inertia;     ///< moment of inertia 2/5 m R² (kg m²)
  std::vector<std::int32_t> material;
  std::vector<std::uint64_t> id;  ///< stable id: survives reordering

  std::size_t size() const { return x.size(); }
  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 angular_velocity(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  Vec3 torque(std::size_t i) const { return {tx[i], ty[i], tz[i]}; }

  void push_back(const Vec3& pos, const Vec3& vel, const Vec3& omega, double r, double m,
                 double inert, std::int32_t mat, std::uint64_t stable_id);
  /// Reorders every array so that new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
  /// Heap bytes held (capacity, not size).
  std::size_t bytes() const;
};

}  // namespace sagmill::dem
