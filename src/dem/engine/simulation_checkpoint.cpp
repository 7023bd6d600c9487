// Checkpoints of the Simulation: everything the next step reads, saved as raw bytes so that
// a restored run continues bit-identically to one that was never stopped. The neighbour
// list saves its own arrays (NeighborList::save_state, neighbor_list_checkpoint.cpp) and
// the walls theirs (Wall::save_state, beside each class).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "dem/engine/simulation_impl.hpp"
#include "dem/engine/state_bytes.hpp"
#include "sagmill/dem/engine/periodic_z.hpp"
#include "sagmill/dem/engine/time_step.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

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

namespace {

std::string at(const Vec3& v) {
  return "(" + detail::num(v.x) + ", " + detail::num(v.y) + ", " + detail::num(v.z) + ") m";
}

// Every check of one particle's state, read from the staged arrays: the set-up's materials,
// the domain and the physics (a sphere of positive, finite size, mass and inertia). Messages
// name the particle by index and stable id.
void check_particle(const detail::StateReader& r, const ParticleData& p, std::size_t i,
                    const MaterialTable& materials, const StateBounds& bounds) {
  const std::string who = "particle " + std::to_string(i) + " (id " + std::to_string(p.id[i]) + ")";
  const int m = p.material[i];
  if (m < 0 || static_cast<std::size_t>(m) >= materials.size()) {
    r.fail("sim.p.material", who + " has material " + std::to_string(m) + "; the set-up has " +
                                 std::to_string(materials.size()) + " (0 to " +
                                 std::to_string(materials.size() - 1) + ")");
  }
  const double radius = p.radius[i];
  const double max_radius = 0.5 * bounds.largest_side();
  if (!(std::isfinite(radius) && radius > 0.0 && radius <= max_radius)) {
    r.fail("sim.p.radius", who + " has radius " + detail::num(radius) +
                               " m; it must be finite, > 0 and at most " + detail::num(max_radius) +
                               " m (half the domain's largest side)");
  }
  const Vec3 x = p.position(i);
  if (!bounds.contains(x)) {
    r.fail("sim.p.x/y/z", who + " lies at " + at(x) + ", outside " + bounds.what + ", [" +
                              detail::num(bounds.lo.x) + ", " + detail::num(bounds.hi.x) + "] x [" +
                              detail::num(bounds.lo.y) + ", " + detail::num(bounds.hi.y) + "] x [" +
                              detail::num(bounds.lo.z) + ", " + detail::num(bounds.hi.z) + "] m");
  }
  const double vmax = bounds.max_speed_m_s;
  const double speed = norm(p.velocity(i));
  if (!(speed <= vmax)) {
    r.fail("sim.p.vx/vy/vz", who + " moves at " + detail::num(speed) + " m/s; the limit is " +
                                 detail::num(vmax) + " m/s (finite, below any granular flow's)");
  }
  const double spin = norm(p.angular_velocity(i)) * radius;
  if (!(spin <= vmax)) {
    r.fail("sim.p.wx/wy/wz", who + " spins with a surface speed of " + detail::num(spin) +
                                 " m/s; the limit is " + detail::num(vmax) + " m/s");
  }
  if (!detail::finite(p.force(i)) || !detail::finite(p.torque(i))) {
    r.fail("sim.p.fx/fy/fz/tx/ty/tz", who + " has force " + detail::fmt(p.force(i)) +
                                          " N and torque " + detail::fmt(p.torque(i)) +
                                          " N m; both must be finite");
  }
  // The engine's mass is ρ 4/3 π R³ of the material; a factor of 1000 either way leaves room
  // for an edited materials file (--allow-changed-inputs) and refuses nonsense.
  const double rho = materials[m].density;
  const double volume = (4.0 / 3.0) * M_PI * radius * radius * radius;
  const double mass = p.mass[i];
  if (!(std::isfinite(mass) && mass >= 1e-3 * rho * volume && mass <= 1e3 * rho * volume)) {
    r.fail("sim.p.mass", who + " has mass " + detail::num(mass) + " kg, a density of " +
                             detail::num(mass / volume) + " kg/m3; its material's is " +
                             detail::num(rho) + " kg/m3 (at most a factor 1000 off)");
  }
  // No body inside its sphere has a moment of inertia above m R² (a solid sphere: 2/5 m R²).
  const double inertia = p.inertia[i];
  if (!(std::isfinite(inertia) && inertia > 0.0 && inertia <= mass * radius * radius)) {
    r.fail("sim.p.inertia", who + " has moment of inertia " + detail::num(inertia) +
                                " kg m2; it must be finite, > 0 and at most m R2 = " +
                                detail::num(mass * radius * radius) + " kg m2");
  }
}

}  // namespace

void Simulation::Impl::restore_state(const io::CheckpointFile& f, const StateBounds& bounds) {
  // A checkpoint is untrusted input: the whole state is read into locals and checked (every
  // length against its section before it is allocated, every index, the physics) before
  // anything of this simulation changes, so that a refused file leaves it as it was.
  const detail::StateReader r(f);
  const std::uint64_t format = r.u64("sim.format");
  if (!supported_format(format)) {
    r.fail("sim.format", "engine state format " + std::to_string(format) +
                             " is not one of the supported 1 and " + std::to_string(kStateFormat));
  }
  const std::string want = setup_fingerprint(settings_, materials_.size(), walls_.size());
  std::string have = r.bytes("sim.setup");
  // States of earlier builds named the skin settings too; the skin comes from the state.
  const auto skin_at = have.find("; skin "), next = have.find("; reorder_every");
  if (skin_at != std::string::npos && next != std::string::npos && skin_at < next) {
    have.erase(skin_at, next - skin_at);
  }
  if (have != want) {
    // (The file's text is shown cut: it is untrusted and may be of any length.)
    if (have.size() > 400) have = have.substr(0, 400) + " ...";
    throw InputError(f.source() + ": checkpoint: saved for a different engine set-up (" + have +
                     ") than this one (" + want + ")");
  }
  if (p_.size() != 0) throw InputError("checkpoint: restore into a simulation with particles");
  check_wall_materials();

  // The particles: their count against the bytes of the arrays, then every array of
  // exactly that many.
  const std::size_t held = r.count<double>("sim.p.x");
  const std::uint64_t n64 =
      r.u64_at_most("sim.particles", std::min<std::uint64_t>(held, 0xffffffffu),
                    "the particles section sim.p.x holds " + std::to_string(held) +
                        "; the engine indexes at most 2^32 - 1");
  const auto n = static_cast<std::size_t>(n64);
  ParticleData p;
  visit_particle_arrays(p, [&](const char* name, auto& v) {
    r.array(name, v, n, "one per particle, sim.particles = " + std::to_string(n));
  });
  std::vector<std::size_t> index_of_id;
  r.array("sim.index_of_id", index_of_id, n, "one per particle");
  for (std::size_t i = 0; i < n; ++i) {
    if (p.id[i] >= n || index_of_id[p.id[i]] != i) {
      r.fail("sim.p.id", "particle " + std::to_string(i) + " has id " + std::to_string(p.id[i]) +
                             ", which sim.index_of_id does not map back to it (ids are 0 to " +
                             std::to_string(n) + " - 1, each once)");
    }
    check_particle(r, p, i, materials_, bounds);
  }

  // The scalars: time and counters, the time step against the set-up's stability limit.
  const double time = r.f64_at_least("sim.time", 0.0, " s");
  const double rayleigh_time = r.f64_positive("sim.rayleigh_time", " s");
  const double dt = r.f64("sim.dt");
  double dmax = 0.0, limit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Material& m = materials_[p.material[i]];
    limit = std::min(limit, dem::rayleigh_time(p.radius[i], m.density, m.shear_modulus, m.poisson));
    dmax = std::max(dmax, 2.0 * p.radius[i]);
  }
  limit *= settings_.rayleigh_fraction;
  if (settings_.time_step > 0.0) {
    if (dt != settings_.time_step) {
      r.fail("sim.dt", "the time step " + detail::num(dt) + " s is not the set-up's time_step " +
                           detail::num(settings_.time_step) + " s");
    }
    if (dt > limit && !settings_.force_time_step) {  // as initialize() refuses it
      r.fail("sim.dt", "the time step " + detail::num(dt) + " s exceeds the stability limit " +
                           detail::num(limit) + " s of these particles (set force_time_step)");
    }
  } else if (!(std::isfinite(dt) && dt > 0.0 && dt <= limit * (1.0 + 1e-9))) {
    r.fail("sim.dt", "the time step " + detail::num(dt) + " s is not in (0, " + detail::num(limit) +
                         " s], the stability limit of these particles (" +
                         detail::num(100.0 * settings_.rayleigh_fraction) +
                         " % of the smallest Rayleigh time)");
  }
  // The clock must still advance by a step: a time beyond 2^40 steps (10^12; a run of 10^6 s
  // takes 10^10 of 10^-4 s) is one a double no longer resolves to the step (at 1e300 s, time
  // += dt changes nothing and a resumed run would never end).
  const double max_time = dt * 0x1p40;
  if (!(time <= max_time)) {
    r.fail("sim.time", "is " + detail::num(time) + " s, beyond 2^40 time steps of " +
                           detail::num(dt) + " s (" + detail::num(max_time) + " s)");
  }
  // The restored forces and torques kick the first half step: a finite but huge one is as
  // bad as a huge speed (fuzz_checkpoint's first finding: a force of 2.7e142 N flung the
  // particle beyond any grid the neighbour list can index).
  for (std::size_t i = 0; i < n; ++i) {
    const double kick = norm(p.force(i)) * 0.5 * dt / p.mass[i];
    const double spin_kick = norm(p.torque(i)) * 0.5 * dt / p.inertia[i] * p.radius[i];
    if (!(kick <= bounds.max_speed_m_s && spin_kick <= bounds.max_speed_m_s)) {
      r.fail("sim.p.fx/fy/fz/tx/ty/tz",
             "particle " + std::to_string(i) + " (id " + std::to_string(p.id[i]) + ") has force " +
                 detail::fmt(p.force(i)) + " N and torque " + detail::fmt(p.torque(i)) +
                 " N m: half a time step would change its speed by " + detail::num(kick) +
                 " m/s and its surface speed by " + detail::num(spin_kick) + " m/s; the limit is " +
                 detail::num(bounds.max_speed_m_s) + " m/s");
    }
  }
  const double max_skin = std::max({10.0 * dmax, settings_.skin, bounds.largest_side()});
  const double skin = r.f64_in("sim.skin", 0.0, max_skin, " m");
  if (settings_.periodic_z.enabled && n > 0 &&
      !periodic_period_fits(settings_.periodic_z.period(), dmax, skin)) {
    r.fail("sim.skin", "with a skin of " + detail::num(skin) + " m the periodic period " +
                           detail::num(settings_.periodic_z.period()) +
                           " m holds fewer than 3 cells of 2 r_max + skin");
  }
  const std::uint64_t step = r.u64("sim.step");
  const std::size_t slots = r.count<std::uint32_t>("sim.nl.neighbors");
  const std::uint64_t pair_contacts = r.u64_at_most(
      "sim.pair_contacts", slots, "the pairs of sim.nl.neighbors: a contact is a listed pair");
  const std::uint64_t rebuilds = r.u64("sim.rebuilds");
  const std::uint64_t reorders = r.u64("sim.reorders");
  const auto rebuilds_since_reorder = static_cast<int>(r.u64_at_most(
      "sim.rebuilds_since_reorder", std::numeric_limits<int>::max(), "the largest int"));
  const bool rebuild_requested = r.flag("sim.rebuild_requested");

  // The wall contact history: CSR by particle, each entry naming a wall of the set-up.
  std::vector<std::uint32_t> wall_offsets, wall_count;
  std::vector<WallEntry> wall_entries;
  std::vector<WallLoad> wall_loads;
  r.array("sim.wall_offsets", wall_offsets, n + 1, "one per particle and one more");
  r.array_at_most("sim.wall_entries", wall_entries, std::numeric_limits<std::uint32_t>::max(),
                  "the history's 32-bit offsets");
  r.array("sim.wall_count", wall_count, n, "one per particle");
  r.array("sim.wall_loads", wall_loads, walls_.size(), "one per wall of the set-up");
  if (wall_offsets[0] != 0) {
    r.fail("sim.wall_offsets", "entry 0 is " + std::to_string(wall_offsets[0]) + ", not 0");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (wall_offsets[i + 1] < wall_offsets[i]) {
      r.fail("sim.wall_offsets", "entry " + std::to_string(i + 1) + " is " +
                                     std::to_string(wall_offsets[i + 1]) + ", below entry " +
                                     std::to_string(i) + " (" + std::to_string(wall_offsets[i]) +
                                     "): the offsets must not decrease");
    }
  }
  if (wall_offsets[n] != wall_entries.size()) {
    r.fail("sim.wall_offsets", "the last entry is " + std::to_string(wall_offsets[n]) +
                                   ", not the " + std::to_string(wall_entries.size()) +
                                   " entries of sim.wall_entries");
  }
  for (std::size_t e = 0; e < wall_entries.size(); ++e) {
    const WallEntry& w = wall_entries[e];
    if (w.wall >= walls_.size()) {
      r.fail("sim.wall_entries", "entry " + std::to_string(e) + " names wall " +
                                     std::to_string(w.wall) + "; the set-up has " +
                                     std::to_string(walls_.size()));
    }
    bool ok = detail::finite(w.force) && detail::finite(w.torque) && std::isfinite(w.power);
    for (int k = 0; k < 3; ++k)
      ok = ok && std::isfinite(w.history.shear[k]) && std::isfinite(w.history.roll[k]);
    if (!ok) {
      r.fail("sim.wall_entries", "entry " + std::to_string(e) +
                                     " holds a value that is not finite (history, force, torque "
                                     "or power)");
    }
  }
  for (std::size_t w = 0; w < wall_loads.size(); ++w) {
    const WallLoad& l = wall_loads[w];
    if (!detail::finite(l.force) || !detail::finite(l.torque) || !std::isfinite(l.power) ||
        l.contacts > wall_entries.size()) {
      r.fail("sim.wall_loads", "the load of wall " + std::to_string(w) + " (force " +
                                   detail::fmt(l.force) + " N, torque " + detail::fmt(l.torque) +
                                   " N m, power " + detail::num(l.power) + " W, " +
                                   std::to_string(l.contacts) +
                                   " contacts) is not finite or counts more contacts than the " +
                                   std::to_string(wall_entries.size()) + " entries");
    }
  }
  // Each wall checks its own state; the engine names the file and the section.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const std::string name = "sim.wall." + std::to_string(w);
    const std::string& bytes = r.bytes(name);
    try {
      walls_[w]->check_state(bytes);
    } catch (const InputError& e) {
      r.fail(name, e.what());
    }
  }
  // The neighbour list, last: it checks its sections against the particles and moves them
  // in only when they pass.
  nl_.set_rolling_history(model_.rolling() == RollingKind::epsd);
  nl_.set_periodic_z(settings_.periodic_z);
  nl_.restore_state(f, p, bounds);

  // Everything passed: move it in.
  model_.init(materials_);
  p_ = std::move(p);
  index_of_id_ = std::move(index_of_id);
  wall_offsets_ = std::move(wall_offsets);
  wall_entries_ = std::move(wall_entries);
  wall_count_ = std::move(wall_count);
  wall_loads_ = std::move(wall_loads);
  dt_ = dt;
  rayleigh_time_ = rayleigh_time;
  skin_ = skin;
  time_ = time;
  step_ = step;
  pair_contacts_ = pair_contacts;
  rebuilds_ = rebuilds;
  reorders_ = reorders;
  rebuilds_since_reorder_ = rebuilds_since_reorder;
  rebuild_requested_ = rebuild_requested;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    walls_[w]->restore_state(f.get("sim.wall." + std::to_string(w)));
  update_wall_reach();
  pack_all();  // the force pass sizes its per-thread scratch itself
  initialized_ = true;
}

}  // namespace sagmill::dem
