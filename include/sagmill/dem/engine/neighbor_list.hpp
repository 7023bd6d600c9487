#pragma once
// Broad phase: a cell grid (cell edge >= largest diameter + skin) sorted by counting
// sort, and a half Verlet list in CSR form. Each pair is stored once, at the particle
// with the smaller stable id, with its contact history (shear spring, rolling spring)
// alongside so that the force loop does no lookups; at a rebuild the history moves to
// the new list by merging the sorted partner ids. A transposed index lets every
// particle gather, in a fixed order, the reactions of the pairs stored at its partners.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sagmill/dem/engine/huge_page_allocator.hpp"
#include "sagmill/dem/engine/particles.hpp"
#include "sagmill/dem/engine/periodic_z.hpp"

namespace sagmill::dem {

/// History of one pair (or wall) contact: Mindlin shear spring and EPSD rolling spring.
struct ContactHistory {
  double shear[3] = {0.0, 0.0, 0.0};
  double roll[3] = {0.0, 0.0, 0.0};
};

/// One spring of a pair's history (3 doubles).
struct Spring {
  double v[3] = {0.0, 0.0, 0.0};
};

/// What a pair stored at its owner passes to its partner: force and torque (zero while
/// the pair does not touch).
struct PairReaction {
  double f[3] = {0.0, 0.0, 0.0};
  double t[3] = {0.0, 0.0, 0.0};
};

class NeighborList {
 public:
  /// Builds the list for cut-off r_i + r_j + skin, carrying the history of every pair
  /// that is still listed. With `periodic_z` enabled, every z is first wrapped into
  /// [lo, hi) (the reference positions of the skin test are the wrapped ones), the grid's
  /// z index wraps around and pairs are found across the boundary by the minimum image;
  /// the period must hold at least 3 cells of 2 r_max + skin (InputError otherwise), so
  /// the three z-neighbour cells are distinct and no pair is listed twice. When `reorder` is true,
  /// `p` is first permuted along the cell order and the permutation (new index k held old index
  /// order[k]) is returned in `order`; otherwise `order` is left empty. Deterministic for any
  /// thread count.
  void build(ParticleData& p, double skin, bool reorder, std::vector<std::uint32_t>& order);

  /// Recomputes the transposed index of the pairs across reaction blocks from `offsets`
  /// and `neighbors`, and clears the reactions (the end of build(); a checkpoint restore
  /// calls it so that the index always follows the current block rule, whatever code saved
  /// the file).
  void build_reaction_index();

  /// Largest squared displacement since the last build.
  double max_displacement2(const ParticleData& p) const;

  /// Positions at the last build (for the displacement test).
  const double* reference_x() const { return x0_.data(); }
  const double* reference_y() const { return y0_.data(); }
  const double* reference_z() const { return z0_.data(); }
  /// Restores the reference positions (checkpoints).
  void set_reference_positions(std::vector<double> x0, std::vector<double> y0,
                               std::vector<double> z0);

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t pair_count() const { return neighbors.size(); }
  std::size_t bytes() const;
  void clear();

  // CSR of pairs by owner: owner i's partners are neighbors[offsets[i] .. offsets[i+1]),
  // sorted by stable id.
  std::vector<std::uint32_t> offsets;
  HugeVector<std::uint32_t> neighbors;
  /// Keep a rolling spring per pair (EPSD); without it, `roll` stays empty and the
  /// force pass moves 24 bytes less per pair.
  bool rolling_history = false;
  /// Keep the previous list and the per-chunk build buffers allocated between builds
  /// (Simulation sets it when rebuilds come every few steps); otherwise they are freed.
  bool keep_build_buffers = false;
  /// Periodic boundary along z (off by default; Simulation sets it from its settings).
  PeriodicZ periodic_z;
  HugeVector<Spring> shear;
  HugeVector<Spring> roll;
  HugeVector<std::uint8_t> touching;  ///< 1 if the pair was in contact at the last force pass
  /// Particles are grouped in reaction blocks of this many consecutive indices (a compact
  /// region, in Morton order), independent of the thread count. The force pass runs a
  /// block on one thread and adds a pair's reaction straight to the partner's sums when
  /// both lie in the same block; only pairs across blocks go through `reaction`. So each
  /// particle's sum has one order, fixed by the data, and the 10^5+ particle beds no
  /// longer stream a 48-byte reaction per listed pair through memory twice.
  static constexpr std::size_t kReactionBlock = 1024;
  static bool same_block(std::size_t i, std::size_t j) {
    return i / kReactionBlock == j / kReactionBlock;
  }
  // Reactions of the pairs across blocks, stored in partner order (slot s writes
  // reaction[reaction_index[s]]), so that the gather streams through them instead of
  // chasing slots whose cache lines the pair pass evicted long ago. One entry per pair
  // across blocks (~15 % of the slots in a settled bed); reaction_index has one entry per
  // slot, meaningful for the pairs across blocks only.
  HugeVector<PairReaction> reaction;
  HugeVector<std::uint32_t> reaction_index;
  // Transposed CSR of the pairs across blocks: reaction[k] for k in
  // [partner_offsets[j], partner_offsets[j+1]) is what particle j receives.
  std::vector<std::uint32_t> partner_offsets;

 private:
  std::vector<double> x0_, y0_, z0_;  // positions at the last build
  // Cell grid scratch, kept to avoid reallocating at every build.
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_items_;
  struct CellItem {
    double x, y, z, r;
    std::uint64_t id;
    std::uint32_t j;
  };
  std::vector<CellItem> cell_data_;  // cell_items_' particles, packed in cell order
  struct FoundPair {
    std::uint64_t partner_id;
    std::uint32_t owner, partner;  // indices
  };
  // One per chunk, each on its own cache line: the search hands chunks to threads one at a
  // time, and every push writes the vector's end pointer (two threads pushing into
  // neighbouring chunks shared that line on every pair).
  struct alignas(64) ChunkOut {
    std::vector<FoundPair> found;  // pairs found by the chunk's particles, any owner
  };
  // Found pairs by owner (CSR over the new `offsets`), partner id and index.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> cand_all_;
  std::vector<ChunkOut> chunks_;
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> old_offsets_;
  HugeVector<std::uint32_t> old_neighbors_;
  HugeVector<Spring> old_shear_, old_roll_;
  HugeVector<std::uint8_t> old_touching_;
  std::vector<std::uint64_t> old_ids_;
  // build_reaction_index scratch: the slots of the pairs across blocks in partner order,
  // and the fill cursors.
  std::vector<std::uint32_t> cross_slots_, fill_;
};

}  // namespace sagmill::dem
