// Checkpoints of the NeighborList: the CSR list with every pair's history and the reference
// positions of the skin test, as raw bytes in sections "sim.nl.*" (the names and layout of
// engine state format 2; format 1 files restore too). The reaction index is derived from
// the list, so it is rebuilt instead of saved.
#include <string>
#include <utility>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::get_raw;
using detail::put_raw;

// The list's arrays by section name: save and restore visit the same list, so they cannot
// drift apart.
template <class Self, class F>
void NeighborList::visit_arrays(Self& nl, F&& f) {
  f("sim.nl.offsets", nl.offsets_), f("sim.nl.neighbors", nl.neighbors_);
  f("sim.nl.shear", nl.shear_), f("sim.nl.roll", nl.roll_), f("sim.nl.touching", nl.touching_);
}

void NeighborList::save_state(io::CheckpointFile& f) const {
  visit_arrays(*this, [&](const char* name, const auto& v) { put_raw(f, name, v); });
  // The reference positions of the skin test (none before the first build).
  const std::size_t nref = offsets_.empty() ? 0 : x0_.size();
  f.put("sim.nl.x0", std::string(reinterpret_cast<const char*>(x0_.data()), nref * sizeof(double)));
  f.put("sim.nl.y0", std::string(reinterpret_cast<const char*>(y0_.data()), nref * sizeof(double)));
  f.put("sim.nl.z0", std::string(reinterpret_cast<const char*>(z0_.data()), nref * sizeof(double)));
}

void NeighborList::restore_state(const io::CheckpointFile& f, std::size_t n) {
  visit_arrays(*this, [&](const char* name, auto& v) { get_raw(f, name, v); });
  std::vector<double> x0, y0, z0;
  get_raw(f, "sim.nl.x0", x0);
  get_raw(f, "sim.nl.y0", y0);
  get_raw(f, "sim.nl.z0", z0);
  const std::size_t slots = neighbors_.size();
  const bool consistent = offsets_.size() == n + 1 && offsets_.back() == slots &&
                          shear_.size() == slots && touching_.size() == slots && x0.size() == n &&
                          y0.size() == n && z0.size() == n &&
                          (rolling_history_ ? roll_.size() == slots : roll_.empty());
  if (!consistent) throw InputError("checkpoint: the neighbour list does not match the particles");
  for (std::size_t s = 0; s < slots; ++s) {
    if (neighbors_[s] >= n) {
      throw InputError("checkpoint: neighbour list slot " + std::to_string(s) + " is out of range");
    }
  }
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
  // The reaction index is derived from the list (format 1 files also hold one, in an older
  // layout; it is not read). The reactions start at zero, as after a build; the next pair
  // pass writes every touching pair's before the gather reads it.
  build_reaction_index();
}

}  // namespace sagmill::dem
