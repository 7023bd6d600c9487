// Checkpoints of the Simulation: everything the next step reads, saved as raw bytes so that
// a restored run continues bit-identically to one that was never stopped. The neighbour
// list saves its own arrays (NeighborList::save_state, neighbor_list_checkpoint.cpp) and
// the walls theirs (Wall::save_state, beside each class).
#include <cstring>
#include <sstream>

#include "dem/engine/simulation_impl.hpp"
#include "dem/engine/state_bytes.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::get_raw;
using detail::kStateFormat;
using detail::put_raw;
using detail::supported_format;

namespace {

// What the set-up must agree on for a state to be restorable into it. The Verlet skin is
// not in it: the skin in use travels with the state ("sim.skin").
std::string setup_fingerprint(const SimulationSettings& s, std::size_t materials,
                              std::size_t walls) {
  std::ostringstream o;
  o.precision(17);
  o << "gravity " << s.gravity.x << ' ' << s.gravity.y << ' ' << s.gravity.z << "; time_step "
    << s.time_step << "; rayleigh_fraction " << s.rayleigh_fraction << "; reorder_every "
    << s.reorder_every << "; max_overlap_fraction " << s.max_overlap_fraction << "; model "
    << s.model.normal << '/' << s.model.damping << '/' << s.model.tangential << '/'
    << s.model.rolling << "; materials " << materials << "; walls " << walls;
  // Only when on, so that states of non-periodic runs keep their fingerprint.
  if (s.periodic_z.enabled) o << "; periodic_z " << s.periodic_z.lo << ' ' << s.periodic_z.hi;
  return o.str();
}

// Every array of the particle state, by section name: save and restore visit the same
// list, so they cannot drift apart.
template <class F>
void visit_particle_arrays(ParticleData& p, F&& f) {
  f("sim.p.x", p.x), f("sim.p.y", p.y), f("sim.p.z", p.z);
  f("sim.p.vx", p.vx), f("sim.p.vy", p.vy), f("sim.p.vz", p.vz);
  f("sim.p.wx", p.wx), f("sim.p.wy", p.wy), f("sim.p.wz", p.wz);
  f("sim.p.fx", p.fx), f("sim.p.fy", p.fy), f("sim.p.fz", p.fz);
  f("sim.p.tx", p.tx), f("sim.p.ty", p.ty), f("sim.p.tz", p.tz);
  f("sim.p.radius", p.radius), f("sim.p.mass", p.mass), f("sim.p.inertia", p.inertia);
  f("sim.p.material", p.material), f("sim.p.id", p.id);
}

}  // namespace

void Simulation::Impl::save_state(io::CheckpointFile& f) const {
  if (!initialized_) throw InputError("checkpoint: the simulation has not been initialised");
  f.put_u64("sim.format", kStateFormat);
  f.put_string("sim.setup", setup_fingerprint(settings_, materials_.size(), walls_.size()));
  f.put_u64("sim.particles", p_.size());
  f.put_f64("sim.dt", dt_);
  f.put_f64("sim.rayleigh_time", rayleigh_time_);
  f.put_f64("sim.skin", skin_);
  f.put_f64("sim.time", time_);
  f.put_u64("sim.step", step_);
  f.put_u64("sim.pair_contacts", pair_contacts_);
  f.put_u64("sim.rebuilds", rebuilds_);
  f.put_u64("sim.reorders", reorders_);
  f.put_u64("sim.rebuilds_since_reorder", static_cast<std::uint64_t>(rebuilds_since_reorder_));
  f.put_u64("sim.rebuild_requested", rebuild_requested_ ? 1 : 0);
  // Particles, in their current order.
  auto put = [&](const char* name, const auto& v) { put_raw(f, name, v); };
  visit_particle_arrays(const_cast<ParticleData&>(p_), put);  // read only
  put_raw(f, "sim.index_of_id", index_of_id_);
  // Neighbour list with its history and the reference positions of the skin test.
  nl_.save_state(f);
  // Wall contact history and loads.
  put_raw(f, "sim.wall_offsets", wall_offsets_);
  put_raw(f, "sim.wall_entries", wall_entries_);
  put_raw(f, "sim.wall_count", wall_count_);
  put_raw(f, "sim.wall_loads", wall_loads_);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    f.put("sim.wall." + std::to_string(w), walls_[w]->save_state());
}

void Simulation::Impl::restore_state(const io::CheckpointFile& f) {
  if (!supported_format(f.get_u64("sim.format"))) {
    throw InputError("checkpoint: engine state format " + std::to_string(f.get_u64("sim.format")) +
                     " is not one of the supported 1 and " + std::to_string(kStateFormat));
  }
  const std::string want = setup_fingerprint(settings_, materials_.size(), walls_.size());
  std::string have = f.get("sim.setup");
  // States of earlier builds named the skin settings too; the skin comes from the state.
  const auto skin = have.find("; skin "), next = have.find("; reorder_every");
  if (skin != std::string::npos && next != std::string::npos && skin < next) {
    have.erase(skin, next - skin);
  }
  if (have != want) {
    throw InputError("checkpoint: saved for a different engine set-up (" + have +
                     ") than this one (" + want + ")");
  }
  if (p_.size() != 0) throw InputError("checkpoint: restore into a simulation with particles");
  model_.init(materials_);
  check_wall_materials();
  dt_ = f.get_f64("sim.dt");
  rayleigh_time_ = f.get_f64("sim.rayleigh_time");
  skin_ = f.get_f64("sim.skin");
  time_ = f.get_f64("sim.time");
  step_ = f.get_u64("sim.step");
  pair_contacts_ = f.get_u64("sim.pair_contacts");
  rebuilds_ = f.get_u64("sim.rebuilds");
  reorders_ = f.get_u64("sim.reorders");
  rebuilds_since_reorder_ = static_cast<int>(f.get_u64("sim.rebuilds_since_reorder"));
  rebuild_requested_ = f.get_u64("sim.rebuild_requested") != 0;
  const std::size_t n = f.get_u64("sim.particles");
  visit_particle_arrays(p_, [&](const char* name, auto& v) {
    get_raw(f, name, v);
    if (v.size() != n) {
      throw InputError(std::string("checkpoint: section ") + name + " has the wrong length");
    }
  });
  get_raw(f, "sim.index_of_id", index_of_id_);
  if (index_of_id_.size() != n) {
    throw InputError("checkpoint: particle arrays of unequal length");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.material[i] < 0 || static_cast<std::size_t>(p_.material[i]) >= materials_.size() ||
        p_.id[i] >= n || index_of_id_[p_.id[i]] != i) {
      throw InputError("checkpoint: particle " + std::to_string(i) +
                       " has an unknown material or an inconsistent id");
    }
  }
  nl_.set_rolling_history(model_.rolling() == RollingKind::epsd);
  nl_.set_periodic_z(settings_.periodic_z);
  nl_.restore_state(f, n);
  get_raw(f, "sim.wall_offsets", wall_offsets_);
  get_raw(f, "sim.wall_entries", wall_entries_);
  get_raw(f, "sim.wall_count", wall_count_);
  get_raw(f, "sim.wall_loads", wall_loads_);
  if (wall_offsets_.size() != n + 1 || wall_offsets_.back() != wall_entries_.size() ||
      wall_loads_.size() != walls_.size()) {
    throw InputError("checkpoint: the wall contact history does not match");
  }
  for (const auto& e : wall_entries_) {
    if (e.wall >= walls_.size()) throw InputError("checkpoint: wall history names no wall");
  }
  for (std::size_t w = 0; w < walls_.size(); ++w)
    walls_[w]->restore_state(f.get("sim.wall." + std::to_string(w)));
  update_wall_reach();
  pack_all();  // the force pass sizes its per-thread scratch itself
  initialized_ = true;
}

}  // namespace sagmill::dem
