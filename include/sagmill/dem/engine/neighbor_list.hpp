#pragma once
// Broad phase: a cell grid (cell edge >= largest diameter + skin) sorted by counting
// sort, and a half Verlet list in CSR form. Each pair is stored once, at the particle
// with the smaller stable id, with its contact history (shear spring, rolling spring)
// alongside so that the force loop does no lookups; at a rebuild the history moves to
// the new list by merging the sorted partner ids. A transposed index lets every
// particle gather, in a fixed order, the reactions of the pairs stored at its partners.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sagmill/dem/engine/huge_page_allocator.hpp"
#include "sagmill/dem/engine/particles.hpp"
#include "sagmill/dem/engine/periodic_z.hpp"
#include "sagmill/dem/engine/state_bounds.hpp"

namespace sagmill::io {
class CheckpointFile;
}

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
  // --- configuration (set by the Simulation before a build or a restore) --------------
  /// Keep a rolling spring per pair (EPSD); without it, roll() stays empty and the force
  /// pass moves 24 bytes less per pair.
  void set_rolling_history(bool on) { rolling_history_ = on; }
  bool rolling_history() const { return rolling_history_; }
  /// Keep the previous list and the per-chunk build buffers allocated between builds
  /// (Simulation sets it when rebuilds come every few steps); otherwise they are freed.
  void set_keep_build_buffers(bool on) { keep_build_buffers_ = on; }
  /// Periodic boundary along z (off by default; Simulation sets it from its settings).
  void set_periodic_z(const PeriodicZ& pz) { periodic_z_ = pz; }
  const PeriodicZ& periodic_z() const { return periodic_z_; }

  /// Builds the list for cut-off r_i + r_j + skin, carrying the history of every pair
  /// that is still listed. With periodic_z() enabled, every z is first wrapped into
  /// [lo, hi) (the reference positions of the skin test are the wrapped ones), the grid's
  /// z index wraps around and pairs are found across the boundary by the minimum image;
  /// the period must hold at least 3 cells of 2 r_max + skin (InputError otherwise), so
  /// the three z-neighbour cells are distinct and no pair is listed twice. When `reorder`
  /// is true, `p` is first permuted along the cell order and the permutation (new index k
  /// held old index order[k]) is returned in `order`; otherwise `order` is left empty.
  /// Deterministic for any thread count.
  void build(ParticleData& p, double skin, bool reorder, std::vector<std::uint32_t>& order);

  /// Wall-clock seconds of every build() so far, by part (timings only: a profile of the
  /// rebuild without a profiler; bench_drum prints them).
  struct BuildTimes {
    double grid_s = 0.0;      ///< bounding box, binning, Morton reorder, packed cell copies
    double search_s = 0.0;    ///< the cell search for pairs within the cut
    double group_s = 0.0;     ///< the pairs grouped by owner (the list's offsets)
    double merge_s = 0.0;     ///< each owner's partners sorted and their history carried over
    double reaction_s = 0.0;  ///< the reaction index across blocks
  };
  const BuildTimes& build_times() const { return build_times_; }

  /// Recomputes the transposed index of the pairs across reaction blocks from offsets()
  /// and neighbors(), and clears the reactions (the end of build(); restore_state calls it
  /// so that the index always follows the current block rule, whatever code saved the
  /// file).
  void build_reaction_index();

  /// Largest squared displacement since the last build.
  double max_displacement2(const ParticleData& p) const;

  /// Positions at the last build (for the displacement test).
  const double* reference_x() const { return x0_.data(); }
  const double* reference_y() const { return y0_.data(); }
  const double* reference_z() const { return z0_.data(); }

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t pair_count() const { return neighbors_.size(); }
  std::size_t bytes() const;
  void clear();

  // --- the list and its history ---------------------------------------------------------
  /// CSR of pairs by owner: owner i's partners are the slots
  /// `[offsets()[i], offsets()[i+1])` of neighbors(), sorted by stable id.
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const HugeVector<std::uint32_t>& neighbors() const { return neighbors_; }
  /// Per slot: the shear spring, the rolling spring (EPSD only, else empty), and 1 if the
  /// pair was in contact at the last force pass.
  const HugeVector<Spring>& shear() const { return shear_; }
  const HugeVector<Spring>& roll() const { return roll_; }
  const HugeVector<std::uint8_t>& touching() const { return touching_; }
  /// Reactions of the pairs across blocks, stored in partner order (slot s writes
  /// reaction()[reaction_index()[s]]), so that the gather streams through them instead of
  /// chasing slots whose cache lines the pair pass evicted long ago. One entry per pair
  /// across blocks (~15 % of the slots in a settled bed); reaction_index() has one entry
  /// per slot, meaningful for the pairs across blocks only.
  const HugeVector<PairReaction>& reaction() const { return reaction_; }
  const HugeVector<std::uint32_t>& reaction_index() const { return reaction_index_; }
  /// Transposed CSR of the pairs across blocks: reaction()[k] for k in
  /// [partner_offsets()[j], partner_offsets()[j+1]) is what particle j receives.
  const std::vector<std::uint32_t>& partner_offsets() const { return partner_offsets_; }
  /// What the force pass writes, slot by slot (valid until the next build, clear or
  /// restore): the histories, the touching flags and the reactions across blocks.
  Spring* shear_data() { return shear_.data(); }
  Spring* roll_data() { return roll_.data(); }
  std::uint8_t* touching_data() { return touching_.data(); }
  PairReaction* reaction_data() { return reaction_.data(); }

  /// Particles are grouped in reaction blocks of this many consecutive indices (a compact
  /// region, in Morton order), independent of the thread count. The force pass runs a
  /// block on one thread and adds a pair's reaction straight to the partner's sums when
  /// both lie in the same block; only pairs across blocks go through reaction(). So each
  /// particle's sum has one order, fixed by the data, and the 10^5+ particle beds no
  /// longer stream a 48-byte reaction per listed pair through memory twice.
  static constexpr std::size_t kReactionBlock = 1024;
  static bool same_block(std::size_t i, std::size_t j) {
    return i / kReactionBlock == j / kReactionBlock;
  }

  // --- checkpoints (neighbor_list_checkpoint.cpp) -----------------------------------------
  /// Adds the list, its pair history and the reference positions to `file` as sections
  /// "sim.nl.*" (the derived reaction index is not saved).
  void save_state(io::CheckpointFile& file) const;
  /// Restores what save_state wrote for `particles` (a restored state, already checked:
  /// the pairs are checked against their count and stable ids) and rebuilds the reaction
  /// index; set_rolling_history and set_periodic_z first, as for a build. The sections are
  /// untrusted input: InputError (naming the file, section, value and bound) unless the
  /// offsets rise from 0 to the slot count, every partner is another particle with a larger
  /// stable id, each owner's partners ascend by id, the histories are finite and the
  /// reference positions lie in `bounds`. A refused state leaves the list as it was.
  void restore_state(const io::CheckpointFile& file, const ParticleData& particles,
                     const StateBounds& bounds);

 private:
  // The grid of one build: bounding box (z: the period when periodic), cell counts per
  // axis and inverse cell edges.
  struct Grid {
    double lo[3];
    long dims[3];
    double inv_cell[3];
    std::size_t cells;
    long coord(double v, int a) const {
      const long c = static_cast<long>((v - lo[a]) * inv_cell[a]);
      return std::min(std::max(c, 0L), dims[a] - 1);
    }
  };
  // The steps of build(), in order.
  void keep_old_list(std::size_t n);
  void wrap_periodic(ParticleData& p) const;
  Grid make_grid(const ParticleData& p, double skin) const;
  void bin(const ParticleData& p, const Grid& grid);
  void reorder_morton(ParticleData& p, const Grid& grid, std::vector<std::uint32_t>& order);
  void pack_cells(const ParticleData& p);
  void find_pairs(const ParticleData& p, const Grid& grid, double skin);
  void group_by_owner(std::size_t n);
  void merge_history(std::size_t n, const std::vector<std::uint32_t>& order,
                     const std::vector<std::uint64_t>& old_ids);
  void release_build_buffers();

  bool rolling_history_ = false;
  bool keep_build_buffers_ = false;
  BuildTimes build_times_;
  PeriodicZ periodic_z_;
  std::vector<std::uint32_t> offsets_;
  HugeVector<std::uint32_t> neighbors_;
  HugeVector<Spring> shear_;
  HugeVector<Spring> roll_;
  HugeVector<std::uint8_t> touching_;
  HugeVector<PairReaction> reaction_;
  HugeVector<std::uint32_t> reaction_index_;
  std::vector<std::uint32_t> partner_offsets_;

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
  // Found pairs by owner (CSR over the new offsets_), partner id and index.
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
