// The wall pass: which spheres each wall can reach between rebuilds, every sphere's wall
// contacts with their history (wall_forces, in the gather), and the bookkeeping of the
// wall entries (CSR by particle: placed after each force pass, moved along a reordering)
// with the wall loads summed in a fixed order.
#include <algorithm>

#include "dem/engine/simulation_impl.hpp"

namespace sagmill::dem {

using detail::chunk_count;
using detail::for_each_chunk;

void Simulation::Impl::update_wall_reach() {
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

void Simulation::Impl::reorder_wall_entries() {
  const std::size_t n = p_.size();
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
}

// Out of line: most particles touch no wall, and inlined this would crowd the gather loop.
template <RollingKind kRolling>
[[gnu::noinline]] void Simulation::Impl::wall_forces(std::size_t chunk, std::size_t i, double dt,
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

template void Simulation::Impl::wall_forces<RollingKind::none>(std::size_t, std::size_t, double,
                                                               Scratch&, Vec3&, Vec3&);
template void Simulation::Impl::wall_forces<RollingKind::cdt>(std::size_t, std::size_t, double,
                                                              Scratch&, Vec3&, Vec3&);
template void Simulation::Impl::wall_forces<RollingKind::epsd>(std::size_t, std::size_t, double,
                                                               Scratch&, Vec3&, Vec3&);

void Simulation::Impl::finish_wall_entries() {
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

}  // namespace sagmill::dem
