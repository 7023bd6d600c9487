#include "sagmill/dem/mesh_drum_wall.hpp"

#include <algorithm>
#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {

MeshDrumWall::MeshDrumWall(TriangleMesh mesh, RotatingFrame motion, int material,
                           MeshDrumWallOptions options)
    : mesh_(std::make_unique<TriangleMesh>(std::move(mesh))),
      motion_(std::move(motion)),
      material_(material),
      options_(options) {
  if (mesh_->empty()) throw InputError("drum wall: the mesh has no triangles");
  features_ = std::make_unique<MeshFeatures>(*mesh_, options_.coplanar_tolerance_rad,
                                             options_.smooth_angle_rad);
  bvh_ = std::make_unique<MeshBvh>(*mesh_);
  offset_.assign(1, 0);
}

MeshDrumWall::~MeshDrumWall() = default;

void MeshDrumWall::set_time(double t) {
  motion_.set_time(t);
}

void MeshDrumWall::rebuild(std::size_t n, const double* x, const double* y, const double* z,
                           const double* radius, double skin) {
  skin_ = std::max(skin, 0.0);
  allowance_ = options_.rotation_allowance_m >= 0.0 ? options_.rotation_allowance_m : skin_;
  theta_at_rebuild_ = motion_.angle();
  centre0_.resize(n);
  reach_.resize(n);
  std::vector<std::vector<std::uint32_t>> lists(n);
  double max_rho = 0.0;
  const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(dynamic, 64) reduction(max : max_rho)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const Vec3 c = motion_.to_drum({x[i], y[i], z[i]});
    centre0_[i] = c;
    reach_[i] = radius[i] + skin_ + allowance_;
    bvh_->candidates(c, radius[i], skin_ + allowance_, lists[i]);
    max_rho = std::max(max_rho, std::hypot(c.x, c.y));
  }
  max_rho_ = max_rho;
  offset_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    offset_[i + 1] = offset_[i] + lists[i].size();
  ids_.resize(offset_.back());
  for (std::size_t i = 0; i < n; ++i) {
    std::copy(lists[i].begin(), lists[i].end(),
              ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i]));
  }
  stale_.store(0, std::memory_order_relaxed);
}

void MeshDrumWall::find_contacts(std::size_t i, const Vec3& centre, double radius,
                                 std::vector<WallContact>& out) const {
  const Vec3 c = motion_.to_drum(centre);
  const std::size_t first = out.size();
  if (i < centre0_.size() && radius + norm(c - centre0_[i]) <= reach_[i]) {
    sphere_mesh_contacts(*features_, ids_.data() + offset_[i], offset_[i + 1] - offset_[i], c,
                         radius, out);
  } else {
    thread_local std::vector<std::uint32_t> direct;
    bvh_->candidates(c, radius, 0.0, direct);
    sphere_mesh_contacts(*features_, direct.data(), direct.size(), c, radius, out);
    stale_.fetch_add(1, std::memory_order_relaxed);
  }
  for (std::size_t k = first; k < out.size(); ++k) {
    WallContact& w = out[k];
    w.point = motion_.to_world(w.point);
    w.normal = motion_.to_world(w.normal);
    w.wall_velocity = motion_.wall_velocity(w.point);
  }
}

std::vector<std::uint32_t> MeshDrumWall::cached_candidates(std::size_t i) const {
  if (i + 1 >= offset_.size()) return {};
  return {ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i]),
          ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i + 1])};
}

bool MeshDrumWall::needs_rebuild() const {
  if (centre0_.empty()) return false;
  return std::abs(motion_.angle() - theta_at_rebuild_) * max_rho_ > 0.5 * skin_ + allowance_;
}

}  // namespace sagmill::dem
