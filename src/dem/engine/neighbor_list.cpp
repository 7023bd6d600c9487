#include "sagmill/dem/engine/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "dem/engine/parallel.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::for_each_chunk;

namespace {

// Spreads the low 21 bits of v so that two zero bits follow each (for 3-D Morton codes).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// Stable counting sort of the indices [0, keys.size()) by key, keys < buckets:
// start[b] .. start[b+1] delimit bucket b in items. O(N + buckets).
template <class Keys, class Items>
void bucket_sort(const Keys& keys, std::size_t buckets, std::vector<std::uint32_t>& start,
                 Items& items) {
  start.assign(buckets + 1, 0);
  for (const auto k : keys)
    ++start[k + 1];
  for (std::size_t b = 0; b < buckets; ++b)
    start[b + 1] += start[b];
  items.resize(keys.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < keys.size(); ++i)
    items[fill[keys[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace

void NeighborList::clear() {
  offsets_.assign(1, 0);
  neighbors_.clear();
  shear_.clear();
  roll_.clear();
  touching_.clear();
  reaction_.clear();
  reaction_index_.clear();
  partner_offsets_.assign(1, 0);
  x0_.clear();
  y0_.clear();
  z0_.clear();
}

double NeighborList::max_displacement2(const ParticleData& p) const {
  const auto n = static_cast<long>(p.size());
  if (x0_.size() != p.size()) return std::numeric_limits<double>::infinity();
  double m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m) if (n >= detail::kParallelMin)
  for (long k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    m = std::max(m, dx * dx + dy * dy + dz * dz);
  }
  return m;
}

void NeighborList::build(ParticleData& p, double skin, bool reorder,
                         std::vector<std::uint32_t>& order) {
  order.clear();
  const std::size_t n = p.size();
  if (n > std::numeric_limits<std::uint32_t>::max() - 1) {
    throw InputError("neighbour list: at most 4e9 particles");
  }
  keep_old_list(n);
  if (n == 0) {
    clear();
    return;
  }
  double t = omp_get_wtime();
  // Adds the seconds since t to `acc`; t becomes now.
  const auto lap = [&t](double& acc) {
    const double now = omp_get_wtime();
    acc += now - t;
    t = now;
  };
  BuildTimes& bt = build_times_;
  wrap_periodic(p);
  const Grid grid = make_grid(p, skin);
  bin(p, grid);
  if (reorder) {
    old_ids_ = p.id;
    reorder_morton(p, grid, order);
  }
  pack_cells(p);
  lap(bt.grid_s);
  find_pairs(p, grid, skin);
  lap(bt.search_s);
  group_by_owner(n);
  lap(bt.group_s);
  merge_history(n, order, reorder ? old_ids_ : p.id);
  lap(bt.merge_s);
  build_reaction_index();
  lap(bt.reaction_s);
  if (!keep_build_buffers_) release_build_buffers();
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
}

// The current list becomes the old one, for the history transfer.
void NeighborList::keep_old_list(std::size_t n) {
  offsets_.swap(old_offsets_);
  neighbors_.swap(old_neighbors_);
  shear_.swap(old_shear_);
  roll_.swap(old_roll_);
  touching_.swap(old_touching_);
  if (old_offsets_.empty() || old_offsets_.size() > n + 1) {  // first build (or shrunk)
    old_offsets_.assign(n + 1, 0);
    old_neighbors_.clear();
  } else {
    // Particles appended since the last build have no old partners.
    old_offsets_.resize(n + 1, old_offsets_.back());
  }
}

// Periodic z: every z into [lo, hi) before binning; between builds positions move
// continuously (the skin test compares with the wrapped reference positions).
void NeighborList::wrap_periodic(ParticleData& p) const {
  const PeriodicZ pz = periodic_z_;
  if (!pz.enabled) return;
  const auto nn = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) if (nn >= detail::kParallelMin)
  for (long k = 0; k < nn; ++k) {
    const auto i = static_cast<std::size_t>(k);
    p.z[i] = pz.wrap(p.z[i]);
  }
}

// Grid over the bounding box. Min/max reductions are exact, so the grid is the same for
// any thread count.
NeighborList::Grid NeighborList::make_grid(const ParticleData& p, double skin) const {
  const std::size_t n = p.size();
  const PeriodicZ pz = periodic_z_;
  double lo[3] = {p.x[0], p.y[0], p.z[0]}, hi[3] = {p.x[0], p.y[0], p.z[0]};
  double rmax = 0.0;
  {
    double lx = lo[0], ly = lo[1], lz = lo[2], hx = hi[0], hy = hi[1], hz = hi[2];
    const auto nn = static_cast<long>(n);
#pragma omp parallel for reduction(min           \
                                   : lx, ly, lz) \
    reduction(max                                \
              : hx, hy, hz, rmax) if (nn >= detail::kParallelMin)
    for (long k = 0; k < nn; ++k) {
      const auto i = static_cast<std::size_t>(k);
      lx = std::min(lx, p.x[i]);
      ly = std::min(ly, p.y[i]);
      lz = std::min(lz, p.z[i]);
      hx = std::max(hx, p.x[i]);
      hy = std::max(hy, p.y[i]);
      hz = std::max(hz, p.z[i]);
      rmax = std::max(rmax, p.radius[i]);
    }
    lo[0] = lx, lo[1] = ly, lo[2] = lz, hi[0] = hx, hi[1] = hy, hi[2] = hz;
  }
  if (!std::isfinite(lo[0] + lo[1] + lo[2] + hi[0] + hi[1] + hi[2])) {
    throw SimulationError("neighbour list: a particle position is not finite");
  }
  if (!std::isfinite((hi[0] - lo[0]) + (hi[1] - lo[1]) + (hi[2] - lo[2]))) {
    throw SimulationError("neighbour list: the particles spread over more than a double holds");
  }
  double cell = 2.0 * rmax + skin;
  const double period = pz.period();
  if (pz.enabled) {
    if (!periodic_period_fits(period, 2.0 * rmax, skin)) {
      throw InputError("neighbour list: the periodic z period " + std::to_string(period) +
                       " m holds fewer than 3 cells of 2 r_max + skin = " + std::to_string(cell) +
                       " m");
    }
    lo[2] = pz.lo;
    hi[2] = pz.hi;
  }
  Grid g{};
  long* dims = g.dims;
  const double max_cells = std::max(64.0, 4.0 * static_cast<double>(n));
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) {
      // Cells per axis, capped before the conversion (a particle flung 1e140 m away is
      // finite, but its cell count is no long): the coarsening below takes it from there.
      dims[a] = static_cast<long>(std::min(std::floor((hi[a] - lo[a]) / cell), 1e15)) + 1;
      // Periodic z: whole cells over the period, at least 3 (edge period/dims >= 2 r + skin).
      if (a == 2 && pz.enabled) {
        dims[a] = std::max(3L, static_cast<long>(std::floor(period / cell)));
      }
      total *= static_cast<double>(dims[a]);
    }
    if (total <= max_cells) break;
    // A sparse cloud (a few particles far away): coarser cells keep the grid O(N).
    cell *= std::max(1.01, std::cbrt(total / max_cells));
  }
  g.cells = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  for (int a = 0; a < 3; ++a)
    g.lo[a] = lo[a];
  g.inv_cell[0] = 1.0 / cell;
  g.inv_cell[1] = 1.0 / cell;
  g.inv_cell[2] = pz.enabled ? static_cast<double>(dims[2]) / period : 1.0 / cell;
  return g;
}

// Each particle's cell, and the particles sorted by cell (stable: index order within a
// cell).
void NeighborList::bin(const ParticleData& p, const Grid& grid) {
  const std::size_t n = p.size();
  cell_of_.resize(n);
  const auto nn = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (nn >= detail::kParallelMin)
  for (long k = 0; k < nn; ++k) {
    const auto i = static_cast<std::size_t>(k);
    cell_of_[i] = static_cast<std::uint32_t>(
        (grid.coord(p.x[i], 0) * grid.dims[1] + grid.coord(p.y[i], 1)) * grid.dims[2] +
        grid.coord(p.z[i], 2));
  }
  bucket_sort(cell_of_, grid.cells, cell_start_, cell_items_);
}

// Z-order (Morton) of the cells: neighbours in every direction land close in memory.
// Row-major order would put the x-neighbours a whole y-z slab apart, which at 1e5+
// particles no longer fits in L2. The non-empty cells are sorted by their code, and each
// cell's particles follow in index order (the bucket sort is stable): the order that
// sorting the particles by (code, index) gives, for a sort over fewer elements.
void NeighborList::reorder_morton(ParticleData& p, const Grid& grid,
                                  std::vector<std::uint32_t>& order) {
  const std::size_t n = p.size();
  const long* dims = grid.dims;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  for (std::size_t c = 0; c < grid.cells; ++c) {
    if (cell_start_[c + 1] == cell_start_[c]) continue;
    const auto cl = static_cast<long>(c);
    const auto cz = static_cast<std::uint64_t>(cl % dims[2]);
    const auto cy = static_cast<std::uint64_t>((cl / dims[2]) % dims[1]);
    const auto cx = static_cast<std::uint64_t>(cl / (dims[2] * dims[1]));
    keyed.emplace_back((spread_bits(cx) << 2) | (spread_bits(cy) << 1) | spread_bits(cz),
                       static_cast<std::uint32_t>(c));
  }
  std::sort(keyed.begin(), keyed.end());
  // A cell's particles stay contiguous and in the same order under the new numbering,
  // so cell_start_ is unchanged and cell_items_ only needs their new indices.
  order.resize(n);
  std::vector<std::uint32_t> items(n);
  std::uint32_t k = 0;
  for (const auto& key : keyed) {
    const std::uint32_t c = key.second;
    for (std::uint32_t q = cell_start_[c]; q < cell_start_[c + 1]; ++q, ++k) {
      order[k] = cell_items_[q];
      items[q] = k;
    }
  }
  cell_items_.swap(items);
  p.permute(order);
  std::vector<std::uint32_t> cells(n);
  for (std::size_t q = 0; q < n; ++q)
    cells[q] = cell_of_[order[q]];
  cell_of_.swap(cells);
}

// What the search reads of a candidate, copied in cell order: one sequential stream
// instead of five gathers per candidate.
void NeighborList::pack_cells(const ParticleData& p) {
  const std::size_t n = p.size();
  cell_data_.resize(n);
  const auto nn = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (nn >= detail::kParallelMin)
  for (long q = 0; q < nn; ++q) {
    const std::uint32_t j = cell_items_[static_cast<std::size_t>(q)];
    cell_data_[static_cast<std::size_t>(q)] = {p.x[j], p.y[j], p.z[j], p.radius[j], p.id[j], j};
  }
}

// Every pair once: particle i meets the later particles of its own cell and the particles
// of the 13 forward neighbour cells (half of the 26; the other half meet i from theirs).
// Distance first: it rejects ~85 % of the candidates. The pair goes to its owner, the
// particle with the smaller stable id. Dynamic: the search costs more where the charge is
// dense; outputs are per chunk.
void NeighborList::find_pairs(const ParticleData& p, const Grid& grid, double skin) {
  const std::size_t n = p.size();
  // The grid in locals of this frame, as the search loop has always read it.
  const long dims[3] = {grid.dims[0], grid.dims[1], grid.dims[2]};
  const PeriodicZ pz = periodic_z_;
  const CellItem* items = cell_data_.data();
  const std::size_t nchunks = detail::chunk_count(n);
  if (chunks_.size() < nchunks) chunks_.resize(nchunks);
  detail::for_each_chunk_balanced(n, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    std::vector<FoundPair>& found = chunks_[chunk].found;
    found.clear();
    // Locals, not captured references: the push may call the allocator, after which the
    // compiler would reload every captured value inside the hot loop.
    const double sk = skin;
    const CellItem* const cells = items;
    const std::uint32_t* const start = cell_start_.data();
    const bool periodic = pz.enabled;
    for (std::size_t i = begin; i < end; ++i) {
      const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
      const std::uint64_t idi = p.id[i];
      const auto ii = static_cast<std::uint32_t>(i);
      const std::uint32_t c = cell_of_[i];
      const long cz = static_cast<long>(c) % dims[2];
      const long cy = (static_cast<long>(c) / dims[2]) % dims[1];
      const long cx = static_cast<long>(c) / (dims[2] * dims[1]);
      // The minimum image is a separate instantiation so the open case has no branch.
      auto scan = [&](std::uint32_t kb, std::uint32_t ke, auto periodic_z) {
        for (std::uint32_t k = kb; k < ke; ++k) {
          const CellItem& q = cells[k];
          const double dx = xi - q.x, dy = yi - q.y;
          double dz = zi - q.z;
          if constexpr (decltype(periodic_z)::value) dz = pz.image(dz);
          const double cut = ri + q.r + sk;
          if (dx * dx + dy * dy + dz * dz < cut * cut) {
            if (q.id > idi) {
              found.push_back({q.id, ii, q.j});
            } else {
              found.push_back({idi, q.j, ii});
            }
          }
        }
      };
      auto scan_range = [&](long row, long z0, long z1) {
        const std::uint32_t kb = start[static_cast<std::size_t>(row + z0)];
        const std::uint32_t ke = start[static_cast<std::size_t>(row + z1 + 1)];
        if (periodic) {
          scan(kb, ke, std::true_type{});
        } else {
          scan(kb, ke, std::false_type{});
        }
      };
      // Own cell: the particles after i (cell items are in index order).
      {
        const long row = (cx * dims[1] + cy) * dims[2];
        std::uint32_t kb = start[static_cast<std::size_t>(row + cz)];
        const std::uint32_t ke = start[static_cast<std::size_t>(row + cz + 1)];
        while (kb < ke && cells[kb].j <= ii)
          ++kb;
        if (periodic) {
          scan(kb, ke, std::true_type{});
        } else {
          scan(kb, ke, std::false_type{});
        }
        // The cell above in the same column (wrapping when periodic; dims[2] >= 3 there, so
        // it is neither this cell nor the one below).
        if (cz + 1 < dims[2]) {
          scan_range(row, cz + 1, cz + 1);
        } else if (periodic) {
          scan_range(row, 0, 0);
        }
      }
      // Four forward columns, each with its three z-neighbours: one contiguous item range,
      // or two when the periodic z index wraps.
      long zr[2][2] = {{std::max(cz - 1, 0L), std::min(cz + 1, dims[2] - 1)}, {0, -1}};
      if (periodic && cz == 0) {
        zr[1][0] = zr[1][1] = dims[2] - 1;
      } else if (periodic && cz == dims[2] - 1) {
        zr[1][0] = zr[1][1] = 0;
      }
      const int nranges = zr[1][1] >= zr[1][0] ? 2 : 1;
      const long columns[4][2] = {{cx, cy + 1}, {cx + 1, cy - 1}, {cx + 1, cy}, {cx + 1, cy + 1}};
      for (const auto& col : columns) {
        if (col[0] >= dims[0] || col[1] < 0 || col[1] >= dims[1]) continue;
        const long row = (col[0] * dims[1] + col[1]) * dims[2];
        for (int r = 0; r < nranges; ++r)
          scan_range(row, zr[r][0], zr[r][1]);
      }
    }
  });
}

// The pairs by owner (in chunk order; each owner's are sorted next, so the order does not
// matter). Their counts are the new list's offsets (the old ones are in old_offsets_ by
// now).
void NeighborList::group_by_owner(std::size_t n) {
  const std::size_t nchunks = detail::chunk_count(n);
  offsets_.assign(n + 1, 0);
  for (std::size_t k = 0; k < nchunks; ++k) {
    for (const FoundPair& f : chunks_[k].found)
      ++offsets_[f.owner + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
    offsets_[i + 1] += offsets_[i];
  cand_all_.resize(offsets_[n]);
  count_.assign(offsets_.begin(), offsets_.end() - 1);  // fill cursors
  for (std::size_t k = 0; k < nchunks; ++k) {
    for (const FoundPair& f : chunks_[k].found)
      cand_all_[count_[f.owner]++] = {f.partner_id, f.partner};
  }
}

// Each owner's partners sorted by id and merged with its old list for the history, written
// straight to the owner's slots (the counts are the final ones). `order` is the build's
// permutation (empty: none); `old_ids` the stable ids by old index.
void NeighborList::merge_history(std::size_t n, const std::vector<std::uint32_t>& order,
                                 const std::vector<std::uint64_t>& old_ids) {
  const bool permuted = !order.empty();
  const bool with_roll = rolling_history_;
  const bool old_roll = old_roll_.size() == old_neighbors_.size() && !old_roll_.empty();
  const std::size_t slots = offsets_[n];
  neighbors_.resize(slots);
  shear_.resize(slots);
  roll_.resize(with_roll ? slots : 0);
  touching_.resize(slots);
  detail::for_each_chunk_balanced(n, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::uint32_t* nbr = neighbors_.data();
    Spring* sh = shear_.data();
    Spring* rl = roll_.data();
    std::uint8_t* touch = touching_.data();
    for (std::size_t i = begin; i < end; ++i) {
      const auto cand_begin = cand_all_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]);
      const auto cand_end = cand_all_.begin() + static_cast<std::ptrdiff_t>(offsets_[i + 1]);
      std::sort(cand_begin, cand_end);
      // Merge with the old list of this particle (both sorted by partner id).
      const std::size_t oi = permuted ? order[i] : i;
      std::uint32_t s = old_offsets_[oi];
      const std::uint32_t se = old_offsets_[oi + 1];
      std::uint32_t at = offsets_[i];
      for (auto it = cand_begin; it != cand_end; ++it, ++at) {
        const auto [pid, j] = *it;
        while (s < se && old_ids[old_neighbors_[s]] < pid)
          ++s;
        nbr[at] = j;
        if (s < se && old_ids[old_neighbors_[s]] == pid) {
          sh[at] = old_shear_[s];
          if (with_roll) rl[at] = old_roll ? old_roll_[s] : Spring{};
          touch[at] = old_touching_[s];
        } else {
          sh[at] = Spring{};
          if (with_roll) rl[at] = Spring{};
          touch[at] = 0;
        }
      }
    }
  });
}

// The previous list and the per-chunk buffers are only needed while building: give the
// memory back (re-allocating at the next build costs less than holding it every step).
// Unless rebuilds come often (a turning drum: every ~7 steps), when the allocations and
// first touches cost more than the memory (keep_build_buffers).
void NeighborList::release_build_buffers() {
  HugeVector<std::uint32_t>().swap(old_neighbors_);
  HugeVector<Spring>().swap(old_shear_);
  HugeVector<Spring>().swap(old_roll_);
  HugeVector<std::uint8_t>().swap(old_touching_);
  std::vector<std::uint64_t>().swap(old_ids_);
  std::vector<ChunkOut>().swap(chunks_);
  std::vector<std::pair<std::uint64_t, std::uint32_t>>().swap(cand_all_);
}

void NeighborList::build_reaction_index() {
  const std::size_t n = size(), slots = neighbors_.size();
  // The pairs across reaction blocks, transposed: partner j receives reaction_[k] for k in
  // [partner_offsets_[j], partner_offsets_[j + 1]), from its owners' slots in slot order (so
  // every particle gathers in one order, whatever the thread count). Counts by atomic
  // increments and a fill by atomic cursors, then each partner's few slots sorted: the
  // same index as a serial pass in slot order, on every thread.
  partner_offsets_.assign(n + 1, 0);
  reaction_index_.resize(slots);
  const std::uint32_t* off = offsets_.data();
  const std::uint32_t* nbr = neighbors_.data();
  std::uint32_t* count = partner_offsets_.data() + 1;
  for_each_chunk(n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      for (std::uint32_t s = off[i]; s < off[i + 1]; ++s) {
        const std::uint32_t j = nbr[s];
        if (same_block(i, j)) continue;
#pragma omp atomic
        ++count[j];
      }
    }
  });
  for (std::size_t j = 0; j < n; ++j)
    partner_offsets_[j + 1] += partner_offsets_[j];
  const std::uint32_t cross = partner_offsets_[n];
  cross_slots_.resize(cross);
  fill_.assign(partner_offsets_.begin(), partner_offsets_.end() - 1);
  std::uint32_t* fill = fill_.data();
  std::uint32_t* cross_slot = cross_slots_.data();
  for_each_chunk(n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      for (std::uint32_t s = off[i]; s < off[i + 1]; ++s) {
        const std::uint32_t j = nbr[s];
        if (same_block(i, j)) continue;
        std::uint32_t k;
#pragma omp atomic capture
        k = fill[j]++;
        cross_slot[k] = s;
      }
    }
  });
  std::uint32_t* index = reaction_index_.data();
  const std::uint32_t* at = partner_offsets_.data();
  for_each_chunk(n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t j = begin; j < end; ++j) {
      std::sort(cross_slot + at[j], cross_slot + at[j + 1]);
      for (std::uint32_t k = at[j]; k < at[j + 1]; ++k)
        index[cross_slot[k]] = k;
    }
  });
  // Pairs within a block have no reaction record (their index is never read).
  // assign() would reallocate to the exact size whenever the list grows, and the kernel
  // then clears every fresh page (measured: 3 % of a 300k-particle run); keep some headroom
  // instead. All entries are zeroed, so the array's bytes depend on the list only.
  if (reaction_.capacity() < cross) {
    HugeVector<PairReaction> grown;
    grown.reserve(cross + cross / 8);
    reaction_.swap(grown);
  }
  reaction_.resize(cross);
  PairReaction* react = reaction_.data();
  const auto nc = static_cast<long>(cross);
#pragma omp parallel for schedule(static) if (nc >= detail::kParallelMin)
  for (long k = 0; k < nc; ++k)
    react[k] = PairReaction{};
}

std::size_t NeighborList::bytes() const {
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t b = cap(offsets_) + cap(neighbors_) + cap(shear_) + cap(roll_) + cap(touching_) +
                  cap(reaction_) + cap(reaction_index_) + cap(partner_offsets_) +
                  cap(cross_slots_) + cap(fill_) + cap(x0_) + cap(y0_) + cap(z0_) + cap(cell_of_) +
                  cap(cell_start_) + cap(cell_items_) + cap(cell_data_) + cap(count_) +
                  cap(old_offsets_) + cap(old_neighbors_) + cap(old_shear_) + cap(old_roll_) +
                  cap(old_touching_) + cap(old_ids_) + cap(cand_all_);
  for (const auto& c : chunks_) {
    b += cap(c.found);
  }
  return b;
}

}  // namespace sagmill::dem
