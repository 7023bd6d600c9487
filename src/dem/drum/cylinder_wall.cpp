#include "sagmill/dem/drum/cylinder_wall.hpp"

#include <cmath>
#include <utility>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

std::shared_ptr<const DrumMotion> require_motion(std::shared_ptr<const DrumMotion> motion,
                                                 const char* wall) {
  if (!motion) throw InputError(std::string(wall) + ": no drum motion given");
  return motion;
}

}  // namespace

CylinderWall::CylinderWall(double radius, int material, std::shared_ptr<const DrumMotion> motion,
                           double z_min, double z_max)
    : radius_(radius),
      material_(material),
      z_min_(z_min),
      z_max_(z_max),
      motion_(require_motion(std::move(motion), "cylinder wall")) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InputError("cylinder wall: the radius must be positive and finite");
  }
  if (!(z_max > z_min)) throw InputError("cylinder wall: z_max must exceed z_min");
}

void CylinderWall::find_contacts(std::size_t, const Vec3& c, double r,
                                 std::vector<WallContact>& out) const {
  if (c.z < z_min_ || c.z > z_max_) return;
  const double rho2 = c.x * c.x + c.y * c.y;
  const double reach = radius_ - r;  // the centre may go this far from the axis freely
  if (reach > 0.0 && rho2 <= reach * reach) return;
  const double rho = std::sqrt(rho2);
  if (rho == 0.0) return;  // on the axis of a shell no wider than the sphere: no direction
  const double overlap = r + rho - radius_;
  if (overlap <= 0.0) return;
  const Vec3 radial{c.x / rho, c.y / rho, 0.0};
  const Vec3 point{radial.x * radius_, radial.y * radius_, c.z};
  out.push_back(
      {point, -radial, overlap, motion_->wall_velocity(point), motion_->angular_velocity(), 0});
}

// The shell is symmetric about its axis, so turning it never brings it nearer a sphere.
void CylinderWall::mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                                  const double* radius, double skin, std::uint8_t* reach) const {
  for (std::size_t i = 0; i < n; ++i) {
    if (z[i] < z_min_ - skin || z[i] > z_max_ + skin) continue;
    const double inner = radius_ - radius[i] - skin;
    if (inner > 0.0 && x[i] * x[i] + y[i] * y[i] <= inner * inner) continue;
    reach[i] = 1;
  }
}

EndPlate::EndPlate(double z0, double normal_z, double radius, int material,
                   std::shared_ptr<const DrumMotion> motion)
    : z0_(z0),
      nz_(normal_z),
      radius_(radius),
      material_(material),
      motion_(require_motion(std::move(motion), "end plate")) {}

void EndPlate::find_contacts(std::size_t, const Vec3& c, double r,
                             std::vector<WallContact>& out) const {
  const double s = (c.z - z0_) * nz_;
  if (!(s < r) || !(s > -r) || std::hypot(c.x, c.y) > radius_) return;
  WallContact w;
  w.normal = {0.0, 0.0, nz_};
  w.point = {c.x, c.y, z0_};
  w.overlap = r - s;
  w.wall_velocity = motion_->wall_velocity(w.point);
  w.wall_angular_velocity = motion_->angular_velocity();
  out.push_back(w);
}

void EndPlate::mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                              const double* radius, double skin, std::uint8_t* reach) const {
  for (std::size_t i = 0; i < n; ++i) {
    const double m = radius[i] + skin;
    if (std::abs(z[i] - z0_) < m && std::hypot(x[i], y[i]) < radius_ + m) reach[i] = 1;
  }
}

// --- checkpoint ----------------------------------------------------------------

std::string CylinderWall::save_state() const {
  detail::ByteWriter w;
  w.scalar(motion_->omega());
  return w.str();
}

void CylinderWall::check_state(const std::string& bytes) const {
  detail::ByteReader r(bytes, "a cylinder wall");
  const double omega = r.scalar<double>("omega");
  if (!std::isfinite(omega)) r.fail("omega is " + detail::num(omega) + " rad/s, not finite");
  r.finish();
}

void CylinderWall::restore_state(const std::string& bytes) {
  // ω: the motion's owner restores the motion; the bytes are only checked.
  check_state(bytes);
}

}  // namespace sagmill::dem
