// The pair pass: every listed pair's geometry, the contact law on the touching ones (the
// kernel in pair_kernel.hpp), each reaction block's force sums, and the integration of the
// particles that need nothing from other blocks while the block is still in cache.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/engine/pair_kernel.hpp"
#include "dem/engine/simulation_impl.hpp"

namespace sagmill::dem {

using detail::for_each_chunk_weighted;
using detail::pair_force_pass;
using detail::PairPass;
using detail::TouchList;

namespace {

constexpr std::size_t kBlockChunks = NeighborList::kReactionBlock / detail::kChunk;
static_assert(NeighborList::kReactionBlock % detail::kChunk == 0,
              "a reaction block is made of whole chunks");

}  // namespace

template <RollingKind kRolling>
void Simulation::Impl::pair_forces(double dt, double kick, bool drift, bool lazy) {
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
  for_each_chunk_weighted(
      n, pair_split_, cost,
      [&, dt](std::size_t chunk, std::size_t begin, std::size_t end) {
        double* const sum_base =
            scratch_[static_cast<std::size_t>(omp_get_thread_num())]->sums.data();
        chunk_contacts_[chunk] = pair_chunk<kRolling>(chunk, begin, end, dt, sum_base);
        // A block's sums are complete once its last chunk is done, except for the reactions
        // from other blocks: particles that receive none are integrated now, while the
        // block is still in cache.
        if ((chunk + 1) % kBlockChunks == 0 || end == n) {
          integrate_finished_block<kRolling>(chunk, dt, kick, drift, lazy, sum_base);
        }
      },
      kBlockChunks);
}

// The chunk's slots, into the block's force sums at `sum_base`; returns the touching pairs.
// (About 110 lines: the slot loop is one piece, its state — slot, owner, the owner's packed
// copy, the touch list — lives in registers across the two alternating passes, and a call
// out of it would spill them.)
template <RollingKind kRolling>
std::size_t Simulation::Impl::pair_chunk(std::size_t chunk, std::size_t begin, std::size_t end,
                                         double dt, double* sum_base) {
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
  constexpr std::size_t kB = NeighborList::kReactionBlock;
  double *fx = sum_base, *fy = sum_base + kB, *fz = sum_base + 2 * kB;
  double *tx = sum_base + 3 * kB, *ty = sum_base + 4 * kB, *tz = sum_base + 5 * kB;
  const PeriodicZ pz = settings_.periodic_z;  // minimum image in z (off: one predicted branch)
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
  return contacts;
}

// The block that ends with `chunk` has all its pair sums: its
// particles that receive no reaction from other blocks and touch no wall are integrated.
// No other block reads them: they are nobody's partner across blocks. (Not after an
// overlap fault, which stops the step before the kick.)
template <RollingKind kRolling>
void Simulation::Impl::integrate_finished_block(std::size_t chunk, double dt, double kick,
                                                bool drift, bool lazy, const double* sum_base) {
  const std::size_t first = chunk - chunk % kBlockChunks;
  for (std::size_t c = first; c <= chunk; ++c) {
    if (!faults_[c].what.empty()) return;
  }
  const std::size_t n = p_.size();
  for (std::size_t c = first; c <= chunk; ++c) {
    integrate_chunk<kRolling, false>(c, c * detail::kChunk, std::min(n, (c + 1) * detail::kChunk),
                                     dt, kick, drift, lazy,
                                     sum_base + (c - first) * detail::kChunk);
  }
}

template void Simulation::Impl::pair_forces<RollingKind::none>(double, double, bool, bool);
template void Simulation::Impl::pair_forces<RollingKind::cdt>(double, double, bool, bool);
template void Simulation::Impl::pair_forces<RollingKind::epsd>(double, double, bool, bool);

}  // namespace sagmill::dem
