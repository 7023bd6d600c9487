// Checkpoints of the NeighborList: the CSR list with every pair's history and the reference
// positions of the skin test, as raw bytes in sections "sim.nl.*" (the names and layout of
// engine state format 2; format 1 files restore too). The reaction index is derived from
// the list, so it is rebuilt instead of saved.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::put_raw;

void NeighborList::save_state(io::CheckpointFile& f) const {
  put_raw(f, "sim.nl.offsets", offsets_);
  put_raw(f, "sim.nl.neighbors", neighbors_);
  put_raw(f, "sim.nl.shear", shear_);
  put_raw(f, "sim.nl.roll", roll_);
  put_raw(f, "sim.nl.touching", touching_);
  // The reference positions of the skin test (none before the first build).
  const std::size_t nref = offsets_.empty() ? 0 : x0_.size();
  f.put("sim.nl.x0", std::string(reinterpret_cast<const char*>(x0_.data()), nref * sizeof(double)));
  f.put("sim.nl.y0", std::string(reinterpret_cast<const char*>(y0_.data()), nref * sizeof(double)));
  f.put("sim.nl.z0", std::string(reinterpret_cast<const char*>(z0_.data()), nref * sizeof(double)));
}

void NeighborList::restore_state(const io::CheckpointFile& f, const ParticleData& p,
                                 const StateBounds& bounds) {
  const detail::StateReader r(f);
  const std::size_t n = p.size();
  // Read into a list of its own, every length against its section before the copy, and
  // moved in once all of it passed: a refused state leaves this list as it was.
  NeighborList in;
  r.array("sim.nl.offsets", in.offsets_, n + 1, "one per particle and one more");
  r.array_at_most("sim.nl.neighbors", in.neighbors_, std::numeric_limits<std::uint32_t>::max(),
                  "the list's 32-bit offsets");
  const std::size_t slots = in.neighbors_.size();
  const std::string per_slot = "one per slot of sim.nl.neighbors";
  r.array("sim.nl.shear", in.shear_, slots, per_slot);
  r.array("sim.nl.touching", in.touching_, slots, per_slot);
  r.array("sim.nl.roll", in.roll_, rolling_history_ ? slots : 0,
          rolling_history_ ? per_slot + " (EPSD rolling)" : "none without EPSD rolling");
  std::vector<double> x0, y0, z0;
  r.array("sim.nl.x0", x0, n, "one per particle");
  r.array("sim.nl.y0", y0, n, "one per particle");
  r.array("sim.nl.z0", z0, n, "one per particle");

  // The CSR: from 0, never decreasing, to the slot count (so every slot range lies in the
  // arrays: the reaction index and the force pass walk them unchecked).
  const auto& off = in.offsets_;
  if (off[0] != 0) r.fail("sim.nl.offsets", "entry 0 is " + std::to_string(off[0]) + ", not 0");
  for (std::size_t i = 0; i < n; ++i) {
    if (off[i + 1] < off[i]) {
      r.fail("sim.nl.offsets", "entry " + std::to_string(i + 1) + " is " +
                                   std::to_string(off[i + 1]) + ", below entry " +
                                   std::to_string(i) + " (" + std::to_string(off[i]) +
                                   "): the offsets must not decrease");
    }
  }
  if (off[n] != slots) {
    r.fail("sim.nl.offsets", "the last entry is " + std::to_string(off[n]) + ", not the " +
                                 std::to_string(slots) + " slots of sim.nl.neighbors");
  }
  // Each pair once, at the particle of the smaller stable id, its partners ascending by id
  // (what a build makes and the history transfer relies on): so no particle is its own
  // partner and no pair is listed twice.
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t last = p.id[i];
    for (std::uint32_t s = off[i]; s < off[i + 1]; ++s) {
      const std::uint32_t j = in.neighbors_[s];
      if (j >= n) {
        r.fail("sim.nl.neighbors", "slot " + std::to_string(s) + " (of particle " +
                                       std::to_string(i) + ") names particle " + std::to_string(j) +
                                       ", but there are " + std::to_string(n));
      }
      if (p.id[j] <= last) {
        r.fail("sim.nl.neighbors",
               "slot " + std::to_string(s) + " (of particle " + std::to_string(i) + ", id " +
                   std::to_string(p.id[i]) + ") names particle " + std::to_string(j) + " of id " +
                   std::to_string(p.id[j]) + ", not above " + std::to_string(last) +
                   ": a pair is stored once, at its smaller id, the partners ascending by id");
      }
      last = p.id[j];
    }
  }
  auto finite_springs = [&](const char* name, const HugeVector<Spring>& v) {
    for (std::size_t s = 0; s < v.size(); ++s) {
      for (const double c : v[s].v) {
        if (!std::isfinite(c)) {
          r.fail(name, "slot " + std::to_string(s) + " holds " + detail::num(c) +
                           " m (a spring must be finite)");
        }
      }
    }
  };
  finite_springs("sim.nl.shear", in.shear_);
  finite_springs("sim.nl.roll", in.roll_);
  for (std::size_t s = 0; s < slots; ++s) {
    if (in.touching_[s] > 1) {
      r.fail("sim.nl.touching", "slot " + std::to_string(s) + " is " +
                                    std::to_string(in.touching_[s]) + ", not a flag (0 or 1)");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 at{x0[i], y0[i], z0[i]};
    if (!bounds.contains(at)) {
      r.fail("sim.nl.x0", "the reference position of particle " + std::to_string(i) + ", (" +
                              detail::num(at.x) + ", " + detail::num(at.y) + ", " +
                              detail::num(at.z) + ") m, lies outside " + bounds.what);
    }
  }

  offsets_.swap(in.offsets_);
  neighbors_.swap(in.neighbors_);
  shear_.swap(in.shear_);
  roll_.swap(in.roll_);
  touching_.swap(in.touching_);
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
  // The reaction index is derived from the list (format 1 files also hold one, in an older
  // layout; it is not read). The reactions start at zero, as after a build; the next pair
  // pass writes every touching pair's before the gather reads it.
  build_reaction_index();
}

}  // namespace sagmill::dem
