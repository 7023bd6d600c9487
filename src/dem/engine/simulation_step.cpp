// The time step: velocity Verlet around the force pass (step(n)), the neighbour-list
// rebuild, the packed kernel copies, and the frame of one force pass (compute_forces: the
// pair pass, then the gather, then the wall-entry bookkeeping).
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/engine/simulation_impl.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::chunk_count;

namespace {
// Adds the seconds since `t0` to `acc` and returns now (the start of the next pass).
double lap(double& acc, double t0) {
  const double now = omp_get_wtime();
  acc += now - t0;
  return now;
}
}  // namespace

void Simulation::Impl::rebuild(bool reorder) {
  // Every rebuild is booked here (the first one, from initialize(), too), so that its parts
  // below add up to no more than rebuild_s.
  const double t_start = omp_get_wtime();
  sync_soa();
  // Frequent rebuilds keep the list's build buffers instead of allocating them anew.
  nl_.set_keep_build_buffers(step_ - step_at_last_rebuild_ < 20);
  step_at_last_rebuild_ = step_;
  const double t_list = omp_get_wtime();
  nl_.build(p_, skin_, reorder, order_);
  phase_times_.rebuild_list_s += omp_get_wtime() - t_list;
  if (!order_.empty()) {
    const std::size_t n = p_.size();
    for (std::size_t k = 0; k < n; ++k)
      index_of_id_[p_.id[k]] = k;
    reorder_wall_entries();
    ++reorders_;
    rebuilds_since_reorder_ = 0;
  }
  // (Periodic z: the build wrapped positions, which the packed copies must see as well.)
  if (!order_.empty() || kpos_.size() != p_.size() || settings_.periodic_z.enabled) pack_all();
  const double t_walls = omp_get_wtime();
  for (auto& w : walls_) {
    if (!order_.empty()) w->reorder(order_);
    w->rebuild(p_.size(), p_.x.data(), p_.y.data(), p_.z.data(), p_.radius.data(), skin_);
  }
  update_wall_reach();
  phase_times_.rebuild_walls_s += omp_get_wtime() - t_walls;
  ++rebuilds_;
  ++rebuilds_since_reorder_;
  rebuild_requested_ = false;
  phase_times_.rebuild_s += omp_get_wtime() - t_start;
}

void Simulation::Impl::pack_all() {
  kpos_.resize(p_.size());
  kdyn_.resize(p_.size());
  const auto n = static_cast<long>(p_.size());
#pragma omp parallel for schedule(static) if (n >= detail::kParallelMin)
  for (long q = 0; q < n; ++q)
    pack(static_cast<std::size_t>(q));
}

void Simulation::Impl::step(std::uint64_t n) {
  try {
    steps(n);
  } catch (...) {
    // Whatever stopped the steps (a fault, the hook, a wall), the caller may look at (or
    // save) the state: the SoA arrays must not lag the packed copies.
    sync_soa();
    throw;
  }
}

void Simulation::Impl::steps(std::uint64_t n) {
  if (!initialized_) initialize();
  const double half = 0.5 * dt_;
  const double limit2 = 0.25 * skin_ * skin_;
  bool drifted = false;
  PhaseTimes& pt = phase_times_;
  for (std::uint64_t k = 0; k < n; ++k) {
    double t0 = omp_get_wtime();
    double moved2 = 0.0;
    if (drifted) {
      // The previous step's force pass already kicked and drifted (one parallel region
      // and barrier fewer per step).
      for (const double d : chunk_moved2_)
        moved2 = std::max(moved2, d);
    } else {
      const auto np = static_cast<long>(p_.size());
      // Velocity Verlet, first half: kick with the forces of the current state, drift.
#pragma omp parallel for schedule(static) if (np >= detail::kParallelMin)
      for (long q = 0; q < np; ++q) {
        const auto i = static_cast<std::size_t>(q);
        const double a = half / p_.mass[i];
        const double b = half / p_.inertia[i];
        p_.vx[i] += a * p_.fx[i];
        p_.vy[i] += a * p_.fy[i];
        p_.vz[i] += a * p_.fz[i];
        p_.wx[i] += b * p_.tx[i];
        p_.wy[i] += b * p_.ty[i];
        p_.wz[i] += b * p_.tz[i];
        p_.x[i] += dt_ * p_.vx[i];
        p_.y[i] += dt_ * p_.vy[i];
        p_.z[i] += dt_ * p_.vz[i];
        pack(i);
      }
      moved2 = nl_.max_displacement2(p_);
    }
    t0 = lap(pt.kick_drift_s, t0);
    time_ += dt_;
    ++step_;
    if (hook_) {
      hook_(self_, time_);
      t0 = lap(pt.hook_s, t0);
    }
    bool wall_moved = false;
    for (auto& w : walls_) {
      w->set_time(time_);
      wall_moved = wall_moved || w->needs_rebuild();
    }
    if (rebuild_requested_ || wall_moved || moved2 > limit2) {
      const bool reorder =
          settings_.reorder_every > 0 && rebuilds_since_reorder_ >= settings_.reorder_every;
      rebuild(reorder);  // (books its own time)
      t0 = omp_get_wtime();
    }
    // Second half: forces of the new state, kick; unless this is the last step, also the
    // next step's first kick and drift, so that step() always returns a synchronised state.
    drifted = k + 1 < n;
    const double passes_before = pt.pair_s + pt.wall_s;
    compute_forces(dt_, half, drifted);
    // compute_forces books its pair and gather passes; the rest of it is bookkeeping.
    pt.bookkeeping_s += omp_get_wtime() - t0 - (pt.pair_s + pt.wall_s - passes_before);
  }
}

template <RollingKind R>
void Simulation::Impl::passes(double dt_history, double kick, bool drift, bool lazy) {
  PhaseTimes& pt = phase_times_;
  const double t0 = omp_get_wtime();
  pair_forces<R>(dt_history, kick, drift, lazy);
  const double t1 = omp_get_wtime();
  check_faults();
  const double t2 = omp_get_wtime();
  gather_forces<R>(dt_history, kick, drift, lazy);
  const double t3 = omp_get_wtime();
  pt.pair_s += t1 - t0;
  pt.wall_s += t3 - t2;
}

void Simulation::Impl::compute_forces(double dt_history, double kick, bool drift) {
  const bool lazy = drift && !(hook_ && hook_reads_particles_);
  const std::size_t chunks = chunk_count(p_.size());
  faults_.assign(chunks, Fault{});
  // Last pass's contacts per chunk weigh the next pair pass's split between threads.
  chunk_weight_contacts_.swap(chunk_contacts_);
  chunk_weight_contacts_.resize(chunks, 0);
  chunk_contacts_.assign(chunks, 0);
  chunk_moved2_.assign(chunks, 0.0);
  wall_count_.resize(p_.size());
  deferred_sums_.resize(p_.size());
  if (wall_chunk_out_.size() < chunks) wall_chunk_out_.resize(chunks);
  if (impacts_.size() < chunks) impacts_.resize(chunks);
  ensure_scratch();
  wall_material_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w)
    wall_material_[w] = walls_[w]->material();
  switch (model_.rolling()) {
    case RollingKind::none:
      passes<RollingKind::none>(dt_history, kick, drift, lazy);
      break;
    case RollingKind::cdt:
      passes<RollingKind::cdt>(dt_history, kick, drift, lazy);
      break;
    case RollingKind::epsd:
      passes<RollingKind::epsd>(dt_history, kick, drift, lazy);
      break;
  }
  finish_wall_entries();
  soa_stale_ = lazy;  // a full pass stored everything
  check_faults();
}

void Simulation::Impl::sync_soa() {
  if (!soa_stale_) return;
  const auto n = static_cast<long>(p_.size());
#pragma omp parallel for schedule(static) if (n >= detail::kParallelMin)
  for (long q = 0; q < n; ++q) {
    const auto i = static_cast<std::size_t>(q);
    const KernelPos& pk = kpos_[i];
    const KernelDyn& dk = kdyn_[i];
    p_.x[i] = pk.x, p_.y[i] = pk.y, p_.z[i] = pk.z;
    p_.vx[i] = dk.vx, p_.vy[i] = dk.vy, p_.vz[i] = dk.vz;
    p_.wx[i] = dk.wx, p_.wy[i] = dk.wy, p_.wz[i] = dk.wz;
  }
  soa_stale_ = false;
}

void Simulation::Impl::check_faults() {
  pair_contacts_ = 0;
  for (const auto c : chunk_contacts_)
    pair_contacts_ += c;
  for (const auto& f : faults_) {
    // The first chunk's fault: the lowest particle index, whatever the thread count.
    if (!f.what.empty()) {
      sync_soa();  // whoever catches this may look at (or save) the state
      throw SimulationError(f.what);
    }
  }
}

}  // namespace sagmill::dem
