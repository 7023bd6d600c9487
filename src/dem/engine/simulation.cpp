#include "sagmill/dem/engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dem/engine/pair_kernel.hpp"
#include "dem/engine/parallel.hpp"
#include "sagmill/dem/engine/time_step.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::chunk_count;
using detail::deterministic_sum;
using detail::for_each_chunk;
using detail::for_each_chunk_balanced;
using detail::for_each_chunk_weighted;
using detail::pair_force_pass;
using detail::PairPass;
using detail::TouchList;

struct Simulation::Scratch {
  std::vector<WallContact> contacts;
  // Force and torque sums of the reaction block that this thread's pair pass is on: they
  // stay in cache, and only those of particles left to the gather go to memory.
  std::vector<double> sums = std::vector<double>(6 * NeighborList::kReactionBlock);
};

namespace {

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string fmt(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void check_setting(bool ok, const std::string& what) {
  if (!ok) throw InputError("DEM settings: " + what);
}

}  // namespace

Simulation::Simulation(SimulationSettings settings, MaterialTable materials)
    : settings_(std::move(settings)), materials_(std::move(materials)), model_(settings_.model) {
  const auto& s = settings_;
  check_setting(finite(s.gravity), "gravity must be finite");
  check_setting(
      std::isfinite(s.time_step) && s.time_step >= 0.0,
      "time_step must be >= 0 (0 picks it from the Rayleigh time), got " + fmt(s.time_step));
  check_setting(s.rayleigh_fraction > 0.0 && s.rayleigh_fraction <= 1.0,
                "rayleigh_fraction must lie in (0, 1], got " + fmt(s.rayleigh_fraction));
  check_setting(std::isfinite(s.skin) && s.skin >= 0.0, "skin must be >= 0, got " + fmt(s.skin));
  check_setting(s.skin_fraction > 0.0 && s.skin_fraction <= 10.0,
                "skin_fraction must lie in (0, 10], got " + fmt(s.skin_fraction));
  check_setting(s.reorder_every >= 0, "reorder_every must be >= 0");
  check_setting(s.max_overlap_fraction > 0.0 && s.max_overlap_fraction <= 1.0,
                "max_overlap_fraction must lie in (0, 1], got " + fmt(s.max_overlap_fraction));
  if (s.periodic_z.enabled) {
    check_setting(std::isfinite(s.periodic_z.lo) && std::isfinite(s.periodic_z.hi),
                  "periodic_z: lo and hi must be finite, got lo = " + fmt(s.periodic_z.lo) +
                      " m, hi = " + fmt(s.periodic_z.hi) + " m");
    check_setting(s.periodic_z.hi > s.periodic_z.lo,
                  "periodic_z: hi must exceed lo, got lo = " + fmt(s.periodic_z.lo) +
                      " m, hi = " + fmt(s.periodic_z.hi) + " m");
  }
}

Simulation::~Simulation() = default;

std::uint64_t Simulation::add_particle(const ParticleSpec& spec) {
  if (!(spec.radius > 0.0) || !std::isfinite(spec.radius)) {
    throw InputError("particle: radius must be positive and finite, got " + fmt(spec.radius));
  }
  if (!finite(spec.position) || !finite(spec.velocity) || !finite(spec.angular_velocity)) {
    throw InputError("particle: position, velocity and angular velocity must be finite");
  }
  const Material& m = materials_[spec.material];  // InputError for an unknown id
  const double mass = m.density * (4.0 / 3.0) * M_PI * spec.radius * spec.radius * spec.radius;
  const std::uint64_t id = index_of_id_.size();
  index_of_id_.push_back(p_.size());
  p_.push_back(spec.position, spec.velocity, spec.angular_velocity, spec.radius, mass,
               0.4 * mass * spec.radius * spec.radius, spec.material, id);
  initialized_ = false;
  return id;
}

std::size_t Simulation::add_wall(std::unique_ptr<Wall> wall) {
  if (!wall) throw InputError("add_wall: null wall");
  walls_.push_back(std::move(wall));
  wall_loads_.emplace_back();
  initialized_ = false;
  return walls_.size() - 1;
}

void Simulation::set_particle_state(std::uint64_t id, const Vec3& position, const Vec3& velocity,
                                    const Vec3& angular_velocity) {
  if (id >= index_of_id_.size()) throw InputError("no particle with id " + std::to_string(id));
  const std::size_t i = index_of_id_[id];
  p_.x[i] = position.x, p_.y[i] = position.y, p_.z[i] = position.z;
  p_.vx[i] = velocity.x, p_.vy[i] = velocity.y, p_.vz[i] = velocity.z;
  p_.wx[i] = angular_velocity.x, p_.wy[i] = angular_velocity.y, p_.wz[i] = angular_velocity.z;
  rebuild_requested_ = true;
  initialized_ = false;
}

void Simulation::initialize() {
  if (materials_.size() == 0) throw InputError("DEM: no materials defined");
  model_.init(materials_);
  check_wall_materials();
  // Rayleigh time of the smallest, stiffest particle.
  rayleigh_time_ = std::numeric_limits<double>::infinity();
  std::size_t critical = 0;
  double rmax = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const Material& m = materials_[p_.material[i]];
    const double tr = dem::rayleigh_time(p_.radius[i], m.density, m.shear_modulus, m.poisson);
    if (tr < rayleigh_time_) rayleigh_time_ = tr, critical = i;
    rmax = std::max(rmax, p_.radius[i]);
  }
  const double limit = settings_.rayleigh_fraction * rayleigh_time_;
  if (settings_.time_step == 0.0) {
    if (p_.size() == 0) throw InputError("DEM: no particles, so no time step can be derived");
    dt_ = limit;
  } else {
    dt_ = settings_.time_step;
    if (dt_ > limit && !settings_.force_time_step) {
      throw InputError("DEM: time step " + fmt(dt_) + " s exceeds the stability limit " +
                       fmt(limit) + " s (" + fmt(100.0 * settings_.rayleigh_fraction) +
                       " % of the Rayleigh time " + fmt(rayleigh_time_) + " s of particle id " +
                       std::to_string(p_.id[critical]) + "); use a step <= " + fmt(limit) +
                       " s or set force_time_step");
    }
  }
  skin_ = settings_.skin > 0.0 ? settings_.skin : settings_.skin_fraction * 2.0 * rmax;
  if (settings_.periodic_z.enabled) {
    const double cell = 2.0 * rmax + skin_, period = settings_.periodic_z.period();
    check_setting(period >= 3.0 * cell,
                  "periodic_z: the period hi - lo = " + fmt(period) +
                      " m must hold at least 3 neighbour-grid cells of 2 r_max + skin = " +
                      fmt(cell) + " m (r_max " + fmt(rmax) + " m, skin " + fmt(skin_) +
                      " m), i.e. be >= " + fmt(3.0 * cell) + " m");
  }
  nl_.set_periodic_z(settings_.periodic_z);
  // Particles appended since the last build keep no wall history yet.
  if (wall_offsets_.empty()) wall_offsets_.assign(1, 0);
  wall_offsets_.resize(p_.size() + 1, wall_offsets_.back());
  const std::size_t threads = static_cast<std::size_t>(omp_get_max_threads());
  while (scratch_.size() < threads)
    scratch_.push_back(std::make_unique<Scratch>());
  pack_all();
  nl_.set_rolling_history(model_.rolling() == RollingKind::epsd);
  rebuild(settings_.reorder_every > 0);
  compute_forces(0.0, 0.0, false);
  initialized_ = true;
}

void Simulation::rebuild(bool reorder) {
  sync_soa();
  // Frequent rebuilds keep the list's build buffers instead of allocating them anew.
  nl_.set_keep_build_buffers(step_ - step_at_last_rebuild_ < 20);
  step_at_last_rebuild_ = step_;
  nl_.build(p_, skin_, reorder, order_);
  if (!order_.empty()) {
    const std::size_t n = p_.size();
    for (std::size_t k = 0; k < n; ++k)
      index_of_id_[p_.id[k]] = k;
    std::vector<std::uint32_t> offsets(n + 1, 0);
    std::vector<WallEntry> entries;
    entries.reserve(wall_entries_.size());
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t o = order_[k];
      for (std::uint32_t e = wall_offsets_[o]; e < wall_offsets_[o + 1]; ++e) {
        entries.push_back(wall_entries_[e]);
      }
      offsets[k + 1] = static_cast<std::uint32_t>(entries.size());
    }
    wall_offsets_.swap(offsets);
    wall_entries_.swap(entries);
    ++reorders_;
    rebuilds_since_reorder_ = 0;
  }
  // (Periodic z: the build wrapped positions, which the packed copies must see as well.)
  if (!order_.empty() || kpos_.size() != p_.size() || settings_.periodic_z.enabled) pack_all();
  for (auto& w : walls_) {
    if (!order_.empty()) w->reorder(order_);
    w->rebuild(p_.size(), p_.x.data(), p_.y.data(), p_.z.data(), p_.radius.data(), skin_);
  }
  update_wall_reach();
  ++rebuilds_;
  ++rebuilds_since_reorder_;
  rebuild_requested_ = false;
}

void Simulation::update_wall_reach() {
  const std::size_t n = p_.size();
  wall_reach_.assign(n, 0);
  if (n == 0 || nl_.size() != n) return;
  // The reference positions are the centres at the last build, which a checkpoint keeps,
  // so a restored run recomputes exactly the same masks.
  const double *x0 = nl_.reference_x(), *y0 = nl_.reference_y(), *z0 = nl_.reference_z();
  const std::size_t chunks = chunk_count(n);
  chunk_reachable_.assign(chunks, walls_.size() > 64 ? detail::kChunk : 0);
  const auto nn = static_cast<long>(n);
  for (std::size_t w = 0; w < walls_.size() && w < 64; ++w) {
    reach_scratch_.assign(n, 0);
    walls_[w]->mark_reachable(n, x0, y0, z0, p_.radius.data(), skin_, reach_scratch_.data());
    const std::uint64_t bit = std::uint64_t{1} << w;
#pragma omp parallel for schedule(static) if (nn >= detail::kParallelMin)
    for (long q = 0; q < nn; ++q) {
      const auto i = static_cast<std::size_t>(q);
      if (reach_scratch_[i] != 0) wall_reach_[i] |= bit;
    }
  }
  for_each_chunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
    std::uint32_t marked = 0;
    for (std::size_t i = begin; i < end; ++i)
      marked += wall_reach_[i] != 0 ? 1 : 0;
    chunk_reachable_[c] += marked;
  });
}

void Simulation::pack_all() {
  kpos_.resize(p_.size());
  kdyn_.resize(p_.size());
  const auto n = static_cast<long>(p_.size());
#pragma omp parallel for schedule(static) if (n >= detail::kParallelMin)
  for (long q = 0; q < n; ++q)
    pack(static_cast<std::size_t>(q));
}

void Simulation::step(std::uint64_t n) {
  if (!initialized_) initialize();
  const double half = 0.5 * dt_;
  const double limit2 = 0.25 * skin_ * skin_;
  bool drifted = false;
  for (std::uint64_t k = 0; k < n; ++k) {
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
    time_ += dt_;
    ++step_;
    if (hook_) hook_(*this, time_);
    bool wall_moved = false;
    for (auto& w : walls_) {
      w->set_time(time_);
      wall_moved = wall_moved || w->needs_rebuild();
    }
    if (rebuild_requested_ || wall_moved || moved2 > limit2) {
      const bool reorder =
          settings_.reorder_every > 0 && rebuilds_since_reorder_ >= settings_.reorder_every;
      rebuild(reorder);
    }
    // Second half: forces of the new state, kick; unless this is the last step, also the
    // next step's first kick and drift, so that step() always returns a synchronised state.
    drifted = k + 1 < n;
    compute_forces(dt_, half, drifted);
  }
}

void Simulation::compute_forces(double dt_history, double kick, bool drift) {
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
  // The caller may have raised the thread count since the last pass.
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  while (scratch_.size() < threads)
    scratch_.push_back(std::make_unique<Scratch>());
  wall_material_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w)
    wall_material_[w] = walls_[w]->material();
  switch (model_.rolling()) {
    case RollingKind::none:
      pair_forces<RollingKind::none>(dt_history, kick, drift, lazy);
      check_faults();
      gather_forces<RollingKind::none>(dt_history, kick, drift, lazy);
      break;
    case RollingKind::cdt:
      pair_forces<RollingKind::cdt>(dt_history, kick, drift, lazy);
      check_faults();
      gather_forces<RollingKind::cdt>(dt_history, kick, drift, lazy);
      break;
    case RollingKind::epsd:
      pair_forces<RollingKind::epsd>(dt_history, kick, drift, lazy);
      check_faults();
      gather_forces<RollingKind::epsd>(dt_history, kick, drift, lazy);
      break;
  }
  finish_wall_entries();
  soa_stale_ = lazy;  // a full pass stored everything
  check_faults();
}

void Simulation::sync_soa() {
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

void Simulation::check_faults() {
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

std::string Simulation::where_when(std::size_t i) const {
  // The packed copy is current inside a step, when the SoA arrays may not be.
  const Vec3 at = i < kpos_.size() ? Vec3{kpos_[i].x, kpos_[i].y, kpos_[i].z} : p_.position(i);
  return "particle id " + std::to_string(p_.id[i]) + " at " + fmt(at) + " m, time " + fmt(time_) +
         " s (step " + std::to_string(step_) + ")";
}

std::string Simulation::overlap_fault(std::size_t i, const std::string& other, double overlap,
                                      double radius) const {
  return "DEM unstable: " + where_when(i) + ": overlap " + fmt(overlap) + " m with " + other +
         " is " + fmt(100.0 * overlap / radius) + " % of the radius " + fmt(radius) + " m (limit " +
         fmt(100.0 * settings_.max_overlap_fraction) + " %); the time step " + fmt(dt_) +
         " s may be too large for this impact speed, or particles were placed overlapping";
}

template <RollingKind kRolling>
void Simulation::pair_forces(double dt, double kick, bool drift, bool lazy) {
  // dt by value: captured by reference it was reloaded through two pointers per contact.
  // Cost of a chunk: its listed pairs, its touching pairs (several times dearer) and its
  // particles. Only the split between threads depends on it, never a result.
  const std::uint32_t* slots = nl_.offsets().data();
  const std::size_t n = p_.size();
  auto cost = [&](std::size_t c) {
    const std::size_t b = c * detail::kChunk, e = std::min(n, b + detail::kChunk);
    return static_cast<double>(slots[e] - slots[b]) +
           4.0 * static_cast<double>(chunk_weight_contacts_[c]) + 3.0 * static_cast<double>(e - b);
  };
  constexpr std::size_t kBlockChunks = NeighborList::kReactionBlock / detail::kChunk;
  static_assert(NeighborList::kReactionBlock % detail::kChunk == 0,
                "a reaction block is made of whole chunks");
  if (!pair_split_) pair_split_ = std::make_unique<detail::ThreadSplit>();
  for_each_chunk_weighted(
      n, *pair_split_, cost,
      [&, dt](std::size_t chunk, std::size_t begin, std::size_t end) {
        // Everything the loop reads is a local of the chunk: through the lambda's captured
        // references the compiler must reload each pointer after every store (the byte-wide
        // `touching` store may alias anything), which cost ~15 % of the pair pass.
        const PairCoefficients* table = model_.table();
        const std::size_t nm = model_.material_count();
        const bool record = record_impacts_;
        const double max_ov = settings_.max_overlap_fraction;
        const std::uint32_t* off = nl_.offsets().data();
        const std::uint32_t* nbr = nl_.neighbors().data();
        Spring* shear = nl_.shear_data();
        Spring* roll = nl_.roll_data();  // empty unless EPSD
        std::uint8_t* touching = nl_.touching_data();
        PairReaction* reaction = nl_.reaction_data();
        const std::uint32_t* reaction_index = nl_.reaction_index().data();
        const KernelPos* pos = kpos_.data();
        const std::size_t nslots = nl_.pair_count();
        constexpr std::size_t kPrefetch = 8;
        const KernelDyn* dyn = kdyn_.data();
        const std::int32_t* mat = p_.material.data();
        const std::size_t block_begin = chunk / kBlockChunks * NeighborList::kReactionBlock;
        double* const sum_base =
            scratch_[static_cast<std::size_t>(omp_get_thread_num())]->sums.data();
        constexpr std::size_t kB = NeighborList::kReactionBlock;
        double *fx = sum_base, *fy = sum_base + kB, *fz = sum_base + 2 * kB;
        double *tx = sum_base + 3 * kB, *ty = sum_base + 4 * kB, *tz = sum_base + 5 * kB;
        const PeriodicZ pz =
            settings_.periodic_z;  // minimum image in z (off: one predicted branch)
        const bool periodic = pz.enabled;
        std::size_t contacts = 0;
        // Each particle's force and torque are summed in memory, contact by contact in the
        // slot order of its reaction block (owners and partners within the block alike), so
        // that the contacts of different particles can share the force pass's two lanes. A
        // block's pairs add to sums anywhere in the block: all of them are zeroed first.
        if (chunk % kBlockChunks == 0) std::fill(sum_base, sum_base + 6 * kB, 0.0);
        // The chunk's slots alternate between two passes: the geometry pass finds up to
        // kTouchBlock touching pairs (and clears the history of those that stopped touching),
        // the force pass evaluates the contact law on that compact list, two pairs at a time.
        const PairPass<KernelPos, KernelDyn> pass{pos,
                                                  dyn,
                                                  mat,
                                                  table,
                                                  nm,
                                                  shear,
                                                  roll,
                                                  reaction,
                                                  reaction_index,
                                                  touching,
                                                  {fx, fy, fz, tx, ty, tz},
                                                  static_cast<std::uint32_t>(block_begin),
                                                  dt,
                                                  record ? &impacts_[chunk] : nullptr};
        // The chunk's first pair (in slot order) whose overlap is beyond the limit.
        const auto report_overlap = [&](const TouchList& touch) {
          for (std::uint32_t q = 0; q < touch.size && faults_[chunk].what.empty(); ++q) {
            const double ri = pos[touch.i[q]].r, rj = pos[touch.j[q]].r;
            const double overlap = (ri + rj) - touch.r[q], r_min = std::min(ri, rj);
            if (overlap > max_ov * r_min) {
              faults_[chunk].what = overlap_fault(
                  touch.i[q], "particle id " + std::to_string(p_.id[touch.j[q]]), overlap, r_min);
            }
          }
        };
        const std::uint32_t s_stop = off[end];
        std::uint32_t s = off[begin];
        std::size_t i = begin;            // owner of slot s
        std::uint32_t next = off[i + 1];  // i's slots end here
        KernelPos pi = pos[i];            // (a copy: few registers are live in this pass)
        while (s < s_stop) {
          TouchList touch;
          double worst_excess = -1.0;  // max over the block of overlap - limit
          for (; s < s_stop && !touch.full(); ++s) {
            while (s == next) {  // (a particle without slots is skipped)
              next = off[++i + 1];
              pi = pos[i];
            }
            // Partners of particles a few slots ahead are not in cache yet at 1e5+ particles:
            // fetch them while this block is being computed.
            if (s + kPrefetch < nslots) __builtin_prefetch(&pos[nbr[s + kPrefetch]]);
            const std::uint32_t j = nbr[s];
            const KernelPos& pj = pos[j];
            Vec3 d{pi.x - pj.x, pi.y - pj.y, pi.z - pj.z};
            if (periodic) d.z = pz.image(d.z);
            const double cut = pi.r + pj.r;
            const double r2 = norm2(d);
            const bool across = !NeighborList::same_block(i, j);
            if (r2 >= cut * cut) {
              if (touching[s]) {
                shear[s] = Spring{};
                if constexpr (kRolling == RollingKind::epsd) roll[s] = Spring{};
                if (across) reaction[reaction_index[s]] = PairReaction{};
                touching[s] = 0;
              }
              continue;
            }
            // What the force pass will read of a touching pair, fetched now: it comes up to
            // kTouchBlock pairs later.
            __builtin_prefetch(&dyn[j]);
            if (across) __builtin_prefetch(&reaction[reaction_index[s]], 1);
            const double r = std::sqrt(r2);
            const Vec3 n = d * (1.0 / r);
            touch.push(s, static_cast<std::uint32_t>(i), j, r, n);
            // The overlap limit is checked after the loop, and only if some pair exceeds it: a
            // possible call in here would make every value live across it spill.
            worst_excess = std::max(worst_excess, (cut - r) - max_ov * std::min(pi.r, pj.r));
          }
          if (worst_excess > 0.0) report_overlap(touch);
          touch.pad();
          pair_force_pass<kRolling>(touch, pass);
          contacts += touch.size;
        }
        chunk_contacts_[chunk] = contacts;
        // A block's sums are complete once its last chunk is done, except for the reactions
        // from other blocks: particles that receive none are integrated now, while the
        // block is still in cache. No other block reads them: they are nobody's partner
        // across blocks. (Not after an overlap fault, which stops the step before the kick.)
        if ((chunk + 1) % kBlockChunks != 0 && end != n) return;
        const std::size_t first = chunk - chunk % kBlockChunks;
        for (std::size_t c = first; c <= chunk; ++c) {
          if (!faults_[c].what.empty()) return;
        }
        for (std::size_t c = first; c <= chunk; ++c) {
          integrate_chunk<kRolling, false>(c, c * detail::kChunk,
                                           std::min(n, (c + 1) * detail::kChunk), dt, kick, drift,
                                           lazy, sum_base + (c - first) * detail::kChunk);
        }
      },
      kBlockChunks);
}

// Out of line: most particles touch no wall, and inlined this would crowd the gather loop.
template <RollingKind kRolling>
[[gnu::noinline]] void Simulation::wall_forces(std::size_t chunk, std::size_t i, double dt,
                                               Scratch& sc, Vec3& f, Vec3& t) {
  const std::uint64_t reach = wall_reach_[i];
  const std::size_t nwalls = walls_.size();
  std::vector<WallEntry>& out = wall_chunk_out_[chunk];
  const KernelPos& pk = kpos_[i];
  const KernelDyn& dk = kdyn_[i];
  const Vec3 xi{pk.x, pk.y, pk.z};
  const double ri = pk.r, mi = dk.m;
  const Vec3 vi{dk.vx, dk.vy, dk.vz}, wi{dk.wx, dk.wy, dk.wz};
  const PairCoefficients* row =
      model_.table() + static_cast<std::size_t>(p_.material[i]) * model_.material_count();
  const double max_ov = settings_.max_overlap_fraction;
  const std::uint32_t ob = wall_offsets_[i], oe = wall_offsets_[i + 1];
  std::uint32_t count = 0;
  // Walls in order, each wall's contacts in its order: the same sequence for any thread
  // count.
  for (std::size_t wall = 0; wall < nwalls; ++wall) {
    if (wall < 64 && ((reach >> wall) & 1U) == 0) continue;
    sc.contacts.clear();
    walls_[wall]->find_contacts(i, xi, ri, sc.contacts);
    const auto w = static_cast<std::uint32_t>(wall);
    for (std::size_t q = 0; q < sc.contacts.size(); ++q) {
      const WallContact& wc = sc.contacts[q];
      // The entry is built in place in the chunk's output (no zeroed temporary to copy).
      WallEntry& e = out.emplace_back();
      e.wall = w;
      e.feature = wc.feature;
      bool onset = true;
      for (std::uint32_t o = ob; o < oe; ++o) {
        if (wall_entries_[o].wall == w && wall_entries_[o].feature == wc.feature) {
          e.history = wall_entries_[o].history;
          onset = false;
          break;
        }
      }
      if (record_impacts_ && onset) {
        const double vn = dot(vi - wc.wall_velocity, wc.normal);
        impacts_[chunk].push_back(
            {p_.material[i], wall_material_[w], static_cast<int>(w), 0.5 * mi * vn * vn});
      }
      if (wc.overlap > max_ov * ri && faults_[chunk].what.empty()) {
        faults_[chunk].what = overlap_fault(i, "wall " + std::to_string(w), wc.overlap, ri);
      }
      ContactKinematics k;
      k.n = wc.normal;
      k.overlap = wc.overlap;
      const double ci = ri - wc.overlap;
      k.v_rel = vi - wc.wall_velocity;
      k.arm_omega = wi * ci;
      k.omega_rel = wi - wc.wall_angular_velocity;
      k.r_eff = ri;
      k.m_eff = mi;
      k.i_roll = p_.inertia[i] + mi * ri * ri;
      const ContactForces c = evaluate_contact<kRolling>(row[wall_material_[w]], k, dt,
                                                         e.history.shear, e.history.roll);
      f += c.force;
      t += c.rolling - cross(k.n, c.tangential) * ci;
      e.force = c.force;
      e.torque = cross(wc.point, -c.force) - c.rolling;
      e.power = dot(c.force, wc.wall_velocity);
      ++count;
    }
  }
  wall_count_[i] = count;
}

template <RollingKind kRolling>
void Simulation::gather_forces(double dt, double kick, bool drift, bool lazy) {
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
  if (!gather_split_) gather_split_ = std::make_unique<detail::ThreadSplit>();
  for_each_chunk_weighted(
      n, *gather_split_, cost, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
        integrate_chunk<kRolling, true>(chunk, begin, end, dt, kick, drift, lazy, nullptr);
      });
}

// Total force and torque (the pair sums, reactions from other blocks, walls, gravity), kick
// and drift of the chunk's particles that are `kDeferred`: those that receive reactions from
// other blocks or may touch a wall (after the whole pair pass), or the others (right after
// their block's pair pass). Either way each particle's arithmetic is the same.
template <RollingKind kRolling, bool kDeferred>
void Simulation::integrate_chunk(std::size_t chunk, std::size_t begin, std::size_t end, double dt,
                                 double kick, bool drift, bool lazy, const double* sums) {
  const bool many_walls = walls_.size() > 64;
  // Everything in locals, as in pair_forces; the rare wall contacts live in wall_forces so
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

void Simulation::non_finite_fault(std::size_t chunk, std::size_t i, const Vec3& v, const Vec3& w) {
  if (!faults_[chunk].what.empty()) return;
  faults_[chunk].what = "DEM unstable: " + where_when(i) + " has a non-finite state (velocity " +
                        fmt(v) + " m/s, angular velocity " + fmt(w) + " rad/s)";
}

void Simulation::finish_wall_entries() {
  const std::size_t n = p_.size();
  const std::size_t chunks = chunk_count(n);
  const std::size_t nw = walls_.size();
  // Chunk bases (serial over chunks), then each chunk places its entries and sums its
  // wall loads in particle order; chunk partials are added in chunk order below.
  chunk_base_.resize(chunks + 1);
  chunk_base_[0] = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    chunk_base_[c + 1] = chunk_base_[c] + static_cast<std::uint32_t>(wall_chunk_out_[c].size());
  }
  wall_offsets_.resize(n + 1);
  wall_offsets_[0] = 0;
  wall_entries_.resize(chunk_base_[chunks]);
  chunk_loads_.assign(chunks * nw, WallLoad{});
  for_each_chunk(n, [&](std::size_t c, std::size_t begin, std::size_t end) {
    std::uint32_t at = chunk_base_[c];
    for (std::size_t i = begin; i < end; ++i) {
      at += wall_count_[i];
      wall_offsets_[i + 1] = at;
    }
    const auto& out = wall_chunk_out_[c];
    std::copy(out.begin(), out.end(), wall_entries_.begin() + static_cast<long>(chunk_base_[c]));
    WallLoad* loads = chunk_loads_.data() + c * nw;
    for (const auto& e : out) {
      WallLoad& l = loads[e.wall];
      l.force -= e.force;
      l.torque += e.torque;
      l.power += e.power;
      ++l.contacts;
    }
  });
  for (auto& l : wall_loads_)
    l = WallLoad{};
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t w = 0; w < nw; ++w) {
      const WallLoad& part = chunk_loads_[c * nw + w];
      WallLoad& l = wall_loads_[w];
      l.force += part.force;
      l.torque += part.torque;
      l.power += part.power;
      l.contacts += part.contacts;
    }
  }
}

std::size_t Simulation::wall_contact_count() const {
  return wall_entries_.size();
}

double Simulation::translational_kinetic_energy() const {
  return deterministic_sum(p_.size(),
                           [&](std::size_t i) { return 0.5 * p_.mass[i] * norm2(p_.velocity(i)); });
}

double Simulation::rotational_kinetic_energy() const {
  return deterministic_sum(p_.size(), [&](std::size_t i) {
    return 0.5 * p_.inertia[i] * norm2(p_.angular_velocity(i));
  });
}

Vec3 Simulation::linear_momentum() const {
  const std::size_t n = p_.size();
  return {deterministic_sum(n, [&](std::size_t i) { return p_.mass[i] * p_.vx[i]; }),
          deterministic_sum(n, [&](std::size_t i) { return p_.mass[i] * p_.vy[i]; }),
          deterministic_sum(n, [&](std::size_t i) { return p_.mass[i] * p_.vz[i]; })};
}

double Simulation::potential_energy() const {
  if (model_.material_count() != materials_.size()) return 0.0;  // not initialised
  const Vec3 g = settings_.gravity;
  return deterministic_sum(p_.size(), [&](std::size_t i) {
    const Vec3 xi = p_.position(i);
    double u = -p_.mass[i] * dot(g, xi);
    const double ri = p_.radius[i];
    const int mi = p_.material[i];
    for (std::uint32_t s = nl_.offsets()[i]; s < nl_.offsets()[i + 1]; ++s) {
      const std::uint32_t j = nl_.neighbors()[s];
      const double cut = ri + p_.radius[j];
      Vec3 d = xi - p_.position(j);
      if (settings_.periodic_z.enabled) d.z = settings_.periodic_z.image(d.z);
      const double r = norm(d);
      if (r < cut) {
        u += HertzNormal::energy(model_.pair(mi, p_.material[j]).e_star, ri * p_.radius[j] / cut,
                                 cut - r);
      }
    }
    thread_local std::vector<WallContact> contacts;
    for (const auto& w : walls_) {
      contacts.clear();
      w->find_contacts(i, xi, ri, contacts);
      for (const auto& c : contacts) {
        u += HertzNormal::energy(model_.pair(mi, w->material()).e_star, ri, c.overlap);
      }
    }
    return u;
  });
}

std::size_t Simulation::memory_bytes() const {
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t b = p_.bytes() + nl_.bytes() + cap(kpos_) + cap(kdyn_) + cap(index_of_id_) +
                  cap(order_) + cap(deferred_sums_) + cap(wall_offsets_) + cap(wall_entries_) +
                  cap(wall_count_) + cap(wall_reach_);
  for (const auto& c : wall_chunk_out_)
    b += cap(c);
  return b;
}

SimulationSettings read_simulation_settings(const io::ConfigSection& s) {
  SimulationSettings out;
  const auto g = s.get_double_array("gravity_m_s2", {0.0, -9.81, 0.0});
  if (g.size() != 3) {
    throw InputError(s.where("gravity_m_s2") + ": needs 3 numbers (x, y, z), got " +
                     std::to_string(g.size()));
  }
  out.gravity = {g[0], g[1], g[2]};
  out.time_step = s.get_double("time_step_s", 0.0, io::Range::non_negative());
  out.rayleigh_fraction = s.get_double("rayleigh_fraction", 0.2, {0.0, 1.0, true, false});
  out.force_time_step = s.get_bool("force_time_step", false);
  out.skin = s.get_double("skin_m", 0.0, io::Range::non_negative());
  out.skin_fraction = s.get_double("skin_fraction", 0.1, {0.0, 10.0, true, false});
  out.reorder_every = static_cast<int>(s.get_int("reorder_every", 10, 0, 1000000));
  out.max_overlap_fraction = s.get_double("max_overlap_fraction", 0.4, {0.0, 1.0, true, false});
  const auto m = s.section("model");
  out.model.normal = m.get_string("normal", "hertz", {"hertz"});
  out.model.damping = m.get_string("damping", "restitution", {"restitution", "none"});
  out.model.tangential = m.get_string("tangential", "mindlin", {"mindlin", "none"});
  out.model.rolling = m.get_string("rolling", "cdt", {"none", "cdt", "epsd"});
  return out;
}

void Simulation::check_wall_materials() const {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const int m = walls_[w]->material();
    if (m < 0 || static_cast<std::size_t>(m) >= materials_.size()) {
      throw InputError("wall " + std::to_string(w) + ": material id " + std::to_string(m) +
                       " is not defined");
    }
  }
}

void Simulation::particle_contact_counts(std::vector<std::uint32_t>& out) const {
  const std::size_t n = p_.size();
  out.assign(n, 0);
  if (nl_.offsets().size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t s = nl_.offsets()[i]; s < nl_.offsets()[i + 1]; ++s) {
        if (nl_.touching()[s]) ++out[i], ++out[nl_.neighbors()[s]];
      }
    }
  }
  if (wall_offsets_.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i)
      out[i] += wall_offsets_[i + 1] - wall_offsets_[i];
  }
}

void Simulation::take_impacts(std::vector<ImpactEvent>& out) {
  out.clear();
  for (auto& chunk : impacts_) {
    out.insert(out.end(), chunk.begin(), chunk.end());
    chunk.clear();
  }
}

}  // namespace sagmill::dem
