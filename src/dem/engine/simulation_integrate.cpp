// The gather and the integration: each particle's total force and torque (its pair sums,
// the reactions from other blocks, its walls, gravity), then the kick and the drift.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/engine/simulation_impl.hpp"

namespace sagmill::dem {

using detail::finite;
using detail::for_each_chunk_weighted;

template <RollingKind kRolling>
void Simulation::Impl::gather_forces(double dt, double kick, bool drift, bool lazy) {
  // What the pair pass left: the particles that receive reactions from other blocks or may
  // touch a wall. Static blocks (each core reads what it wrote in the pair pass) of equal
  // cost: reactions to add, particles, and the wall calls of spheres a wall can reach (dear
  // for the mesh).
  const std::uint32_t* partner_at = nl_.partner_offsets().data();
  const std::size_t n = p_.size();
  auto cost = [&](std::size_t c) {
    const std::size_t b = c * detail::kChunk, e = std::min(n, b + detail::kChunk);
    return static_cast<double>(partner_at[e] - partner_at[b]) + 3.0 * static_cast<double>(e - b) +
           20.0 * static_cast<double>(c < chunk_reachable_.size() ? chunk_reachable_[c] : 0);
  };
  for_each_chunk_weighted(
      n, gather_split_, cost, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
        integrate_chunk<kRolling, true>(chunk, begin, end, dt, kick, drift, lazy, nullptr);
      });
}

// Total force and torque (the pair sums, reactions from other blocks, walls, gravity), kick
// and drift of the chunk's particles that are `kDeferred`: those that receive reactions from
// other blocks or may touch a wall (after the whole pair pass), or the others (right after
// their block's pair pass). Either way each particle's arithmetic is the same.
template <RollingKind kRolling, bool kDeferred>
void Simulation::Impl::integrate_chunk(std::size_t chunk, std::size_t begin, std::size_t end,
                                       double dt, double kick, bool drift, bool lazy,
                                       const double* sums) {
  const bool many_walls = walls_.size() > 64;
  // Everything in locals, as in pair_chunk; the rare wall contacts live in wall_forces so
  // that this loop keeps its registers.
  const Vec3 g = settings_.gravity;
  const double step = dt_, half_kick = kick;
  const bool drift_too = drift;
  // Between the steps of one step(n) call nothing reads the SoA state or the total
  // forces unless a hook that reads them is set: skip those stores (120 bytes per particle-step of
  // memory traffic); sync_soa() restores them before a rebuild, and the last step stores all.
  const bool store = !lazy;
  const std::uint32_t* poff = nl_.partner_offsets().data();
  const PairReaction* reaction = nl_.reaction().data();
  const double *x0 = nl_.reference_x(), *y0 = nl_.reference_y(), *z0 = nl_.reference_z();
  const std::uint64_t* wall_reach = wall_reach_.data();
  std::uint32_t* wall_count = wall_count_.data();
  double *x = p_.x.data(), *y = p_.y.data(), *z = p_.z.data();
  double *vx = p_.vx.data(), *vy = p_.vy.data(), *vz = p_.vz.data();
  double *wx = p_.wx.data(), *wy = p_.wy.data(), *wz = p_.wz.data();
  double *fx = p_.fx.data(), *fy = p_.fy.data(), *fz = p_.fz.data();
  double *tx = p_.tx.data(), *ty = p_.ty.data(), *tz = p_.tz.data();
  KernelPos* kpos = kpos_.data();
  KernelDyn* kdyn = kdyn_.data();
  Scratch& sc = *scratch_[static_cast<std::size_t>(omp_get_thread_num())];
  double moved2 = 0.0;
  if constexpr (kDeferred) wall_chunk_out_[chunk].clear();  // walls come here only
  // The pair sums of the particles left to the gather, packed at the chunk's start in
  // particle order.
  PairReaction* deferred_sum = deferred_sums_.data() + chunk * detail::kChunk;
  constexpr std::size_t kB = NeighborList::kReactionBlock;
  for (std::size_t i = begin; i < end; ++i) {
    const bool deferred = poff[i] != poff[i + 1] || wall_reach[i] != 0 || many_walls;
    Vec3 f, t;
    if constexpr (kDeferred) {
      if (!deferred) continue;
      const PairReaction& d = *deferred_sum++;
      f = Vec3{d.f[0], d.f[1], d.f[2]}, t = Vec3{d.t[0], d.t[1], d.t[2]};
    } else {
      const std::size_t o = i - begin;  // `sums` starts at the chunk
      f = Vec3{sums[o], sums[kB + o], sums[2 * kB + o]};
      t = Vec3{sums[3 * kB + o], sums[4 * kB + o], sums[5 * kB + o]};
      if (deferred) {
        *deferred_sum++ = PairReaction{{f.x, f.y, f.z}, {t.x, t.y, t.z}};
        continue;
      }
    }
    for (std::uint32_t k = poff[i]; k < poff[i + 1]; ++k) {
      f += Vec3{reaction[k].f[0], reaction[k].f[1], reaction[k].f[2]};
      t += Vec3{reaction[k].t[0], reaction[k].t[1], reaction[k].t[2]};
    }
    if (wall_reach[i] != 0 || many_walls) {
      wall_forces<kRolling>(chunk, i, dt, sc, f, t);
    } else {
      wall_count[i] = 0;
    }
    // The state comes from the packed copies (the same values as the SoA arrays, two
    // cache-line streams instead of twelve: at 1e5+ particles the prefetcher cannot
    // follow that many), is updated in registers and stored once.
    const KernelPos pk = kpos[i];
    const KernelDyn dk = kdyn[i];
    const double ri = pk.r, mi = dk.m, ii = dk.inertia;
    f += g * mi;
    if (store) {
      fx[i] = f.x, fy[i] = f.y, fz[i] = f.z;
      tx[i] = t.x, ty[i] = t.y, tz[i] = t.z;
    }
    const double a = half_kick / mi, b = half_kick / ii;
    const Vec3 xi{pk.x, pk.y, pk.z};
    Vec3 v{dk.vx, dk.vy, dk.vz}, w{dk.wx, dk.wy, dk.wz};
    if (half_kick > 0.0) {
      v = Vec3{v.x + a * f.x, v.y + a * f.y, v.z + a * f.z};
      w = Vec3{w.x + b * t.x, w.y + b * t.y, w.z + b * t.z};
    }
    if (!(finite(xi) && finite(v) && finite(w))) non_finite_fault(chunk, i, v, w);
    if (drift_too) {
      v = Vec3{v.x + a * f.x, v.y + a * f.y, v.z + a * f.z};
      w = Vec3{w.x + b * t.x, w.y + b * t.y, w.z + b * t.z};
      const Vec3 xn{xi.x + step * v.x, xi.y + step * v.y, xi.z + step * v.z};
      if (store) x[i] = xn.x, y[i] = xn.y, z[i] = xn.z;
      kpos[i] = {xn.x, xn.y, xn.z, ri};
      kdyn[i] = {v.x, v.y, v.z, mi, w.x, w.y, w.z, ii};
      const double dx = xn.x - x0[i], dy = xn.y - y0[i], dz = xn.z - z0[i];
      moved2 = std::max(moved2, dx * dx + dy * dy + dz * dz);
    }
    if (store) {
      if (!drift_too) x[i] = xi.x, y[i] = xi.y, z[i] = xi.z;  // stale after lazy steps
      vx[i] = v.x, vy[i] = v.y, vz[i] = v.z;
      wx[i] = w.x, wy[i] = w.y, wz[i] = w.z;
    }
  }
  chunk_moved2_[chunk] = std::max(chunk_moved2_[chunk], moved2);
}

template void Simulation::Impl::gather_forces<RollingKind::none>(double, double, bool, bool);
template void Simulation::Impl::gather_forces<RollingKind::cdt>(double, double, bool, bool);
template void Simulation::Impl::gather_forces<RollingKind::epsd>(double, double, bool, bool);
// The pair pass (simulation_pair_pass.cpp) integrates the particles that wait for nothing.
template void Simulation::Impl::integrate_chunk<RollingKind::none, false>(std::size_t, std::size_t,
                                                                          std::size_t, double,
                                                                          double, bool, bool,
                                                                          const double*);
template void Simulation::Impl::integrate_chunk<RollingKind::cdt, false>(std::size_t, std::size_t,
                                                                         std::size_t, double,
                                                                         double, bool, bool,
                                                                         const double*);
template void Simulation::Impl::integrate_chunk<RollingKind::epsd, false>(std::size_t, std::size_t,
                                                                          std::size_t, double,
                                                                          double, bool, bool,
                                                                          const double*);

}  // namespace sagmill::dem
