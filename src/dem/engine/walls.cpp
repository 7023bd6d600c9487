#include "sagmill/dem/engine/walls.hpp"

#include <algorithm>
#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

PlaneWall::PlaneWall(const Vec3& point, const Vec3& normal, int material, const Vec3& velocity)
    : point_(point), velocity_(velocity), material_(material) {
  const double len = norm(normal);
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw InputError("plane wall: the normal must be a non-zero finite vector");
  }
  normal_ = normal / len;
}

void PlaneWall::find_contacts(std::size_t, const Vec3& centre, double radius,
                              std::vector<WallContact>& out) const {
  const double d = dot(centre - point_, normal_);
  const double overlap = radius - d;
  if (overlap <= 0.0) return;
  out.push_back({centre - normal_ * d, normal_, overlap, velocity_, Vec3{}, 0});
}

// A centre more than r + skin from a wall cannot reach it while it moves at most skin/2:
// the margin is twice what is needed, so rounding never decides.
void PlaneWall::mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                               const double* radius, double skin, std::uint8_t* reach) const {
  for (std::size_t i = 0; i < n; ++i) {
    if (dot(Vec3{x[i], y[i], z[i]} - point_, normal_) < radius[i] + skin) reach[i] = 1;
  }
}

BoxWall::BoxWall(const Vec3& lo, const Vec3& hi, int material)
    : lo_(lo), hi_(hi), material_(material) {
  if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) {
    throw InputError("box wall: every component of 'hi' must exceed that of 'lo'");
  }
}

void BoxWall::find_contacts(std::size_t, const Vec3& c, double r,
                            std::vector<WallContact>& out) const {
  const double lo[3] = {lo_.x, lo_.y, lo_.z};
  const double hi[3] = {hi_.x, hi_.y, hi_.z};
  const double p[3] = {c.x, c.y, c.z};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const double d = side == 0 ? p[axis] - lo[axis] : hi[axis] - p[axis];
      const double overlap = r - d;
      if (overlap <= 0.0) continue;
      double n[3] = {0.0, 0.0, 0.0};
      n[axis] = side == 0 ? 1.0 : -1.0;
      const Vec3 normal{n[0], n[1], n[2]};
      out.push_back({c - normal * d, normal, overlap, Vec3{}, Vec3{},
                     static_cast<std::uint64_t>(2 * axis + side)});
    }
  }
}

void BoxWall::mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                             const double* radius, double skin, std::uint8_t* reach) const {
  for (std::size_t i = 0; i < n; ++i) {
    const double m = radius[i] + skin;
    const double nearest = std::min(
        {x[i] - lo_.x, hi_.x - x[i], y[i] - lo_.y, hi_.y - y[i], z[i] - lo_.z, hi_.z - z[i]});
    if (nearest < m) reach[i] = 1;
  }
}

}  // namespace sagmill::dem
