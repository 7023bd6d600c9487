// Checkpoints of the engine: everything the next step reads, saved as raw bytes so that a
// restored run continues bit-identically to one that was never stopped. Also the small
// measurement helpers the probes need (contact counts, impacts), kept here so that the
// hot-loop file stays as the engine's authors wrote it.
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

#include "dem/engine/parallel.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/engine/simulation.hpp"
#include "sagmill/dem/engine/walls.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

// 2: the neighbour list without its derived reaction index (rebuilt on restore); format 1
// files, which also hold it, still restore.
constexpr std::uint64_t kStateFormat = 2;
bool supported_format(std::uint64_t format) {
  return format == 1 || format == 2;
}

template <class C>
void put_raw(io::CheckpointFile& f, const std::string& name, const C& values) {
  using T = typename C::value_type;
  static_assert(std::is_trivially_copyable_v<T>);
  f.put(name, std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)));
}

template <class C>
void get_raw(const io::CheckpointFile& f, const std::string& name, C& out) {
  using T = typename C::value_type;
  static_assert(std::is_trivially_copyable_v<T>);
  const std::string& bytes = f.get(name);
  if (bytes.size() % sizeof(T) != 0) {
    throw InputError("checkpoint: section '" + name + "' has " + std::to_string(bytes.size()) +
                     " bytes, not a multiple of " + std::to_string(sizeof(T)));
  }
  out.resize(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
}

// A flat byte string of length-prefixed arrays and scalars (wall states).
class ByteWriter {
 public:
  template <class T>
  void scalar(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    s_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class C>
  void array(const C& values) {
    using T = typename C::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    scalar(static_cast<std::uint64_t>(values.size()));
    s_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  std::string str() const { return s_; }

 private:
  std::string s_;
};

class ByteReader {
 public:
  ByteReader(const std::string& s, std::string what) : s_(s), what_(std::move(what)) {}
  template <class T>
  T scalar() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class C>
  void array(C& out) {
    using T = typename C::value_type;
    const auto n = scalar<std::uint64_t>();
    if (n > (s_.size() - at_) / sizeof(T)) fail();
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), s_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void finish() const {
    if (at_ != s_.size()) fail();
  }

 private:
  void need(std::size_t n) const {
    if (s_.size() - at_ < n) fail();
  }
  [[noreturn]] void fail() const {
    throw InputError("checkpoint: the state of " + what_ + " is truncated or does not match");
  }
  const std::string& s_;
  std::string what_;
  std::size_t at_ = 0;
};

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

// Every array of the particle state and of the neighbour list, by section name: save and
// restore visit the same list, so they cannot drift apart.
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

template <class F>
void visit_list_arrays(NeighborList& nl, F&& f) {
  f("sim.nl.offsets", nl.offsets), f("sim.nl.neighbors", nl.neighbors);
  f("sim.nl.shear", nl.shear), f("sim.nl.roll", nl.roll), f("sim.nl.touching", nl.touching);
}

}  // namespace

void NeighborList::set_reference_positions(std::vector<double> x0, std::vector<double> y0,
                                           std::vector<double> z0) {
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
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
  if (nl_.offsets.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t s = nl_.offsets[i]; s < nl_.offsets[i + 1]; ++s) {
        if (nl_.touching[s]) ++out[i], ++out[nl_.neighbors[s]];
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

void Simulation::save_state(io::CheckpointFile& f) const {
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
  visit_list_arrays(const_cast<NeighborList&>(nl_), put);
  const std::size_t nref = nl_.offsets.empty() ? 0 : p_.size();
  f.put("sim.nl.x0",
        std::string(reinterpret_cast<const char*>(nl_.reference_x()), nref * sizeof(double)));
  f.put("sim.nl.y0",
        std::string(reinterpret_cast<const char*>(nl_.reference_y()), nref * sizeof(double)));
  f.put("sim.nl.z0",
        std::string(reinterpret_cast<const char*>(nl_.reference_z()), nref * sizeof(double)));
  // Wall contact history and loads.
  put_raw(f, "sim.wall_offsets", wall_offsets_);
  put_raw(f, "sim.wall_entries", wall_entries_);
  put_raw(f, "sim.wall_count", wall_count_);
  put_raw(f, "sim.wall_loads", wall_loads_);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    f.put("sim.wall." + std::to_string(w), walls_[w]->save_state());
}

void Simulation::restore_state(const io::CheckpointFile& f) {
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
  nl_.rolling_history = model_.rolling() == RollingKind::epsd;
  nl_.periodic_z = settings_.periodic_z;
  visit_list_arrays(nl_, [&](const char* name, auto& v) { get_raw(f, name, v); });
  std::vector<double> x0, y0, z0;
  get_raw(f, "sim.nl.x0", x0);
  get_raw(f, "sim.nl.y0", y0);
  get_raw(f, "sim.nl.z0", z0);
  const std::size_t slots = nl_.neighbors.size();
  const bool consistent = nl_.offsets.size() == n + 1 && nl_.offsets.back() == slots &&
                          nl_.shear.size() == slots && nl_.touching.size() == slots &&
                          x0.size() == n && y0.size() == n && z0.size() == n &&
                          (nl_.rolling_history ? nl_.roll.size() == slots : nl_.roll.empty());
  if (!consistent) throw InputError("checkpoint: the neighbour list does not match the particles");
  for (std::size_t s = 0; s < slots; ++s) {
    if (nl_.neighbors[s] >= n) {
      throw InputError("checkpoint: neighbour list slot " + std::to_string(s) + " is out of range");
    }
  }
  nl_.set_reference_positions(std::move(x0), std::move(y0), std::move(z0));
  // The reaction index is derived from the list (format 1 files also hold one, in an older
  // layout; it is not read). The reactions start at zero, as after a build; the next pair
  // pass writes every touching pair's before the gather reads it.
  nl_.build_reaction_index();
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

// --- wall states --------------------------------------------------------------------------

std::string CylinderWall::save_state() const {
  ByteWriter w;
  w.scalar(omega_);
  return w.str();
}

void CylinderWall::restore_state(const std::string& bytes) {
  ByteReader r(bytes, "a cylinder wall");
  omega_ = r.scalar<double>();
  r.finish();
}

std::string MeshDrumWall::save_state() const {
  ByteWriter w;
  w.scalar(static_cast<std::uint8_t>(motion_.mode() == RotatingFrame::Mode::driven));
  w.scalar(motion_.time());
  w.scalar(motion_.angle());
  w.scalar(motion_.omega());
  w.array(offset_);
  w.array(ids_);
  w.array(centre0_);
  w.array(reach_);
  w.scalar(skin_);
  w.scalar(allowance_);
  w.scalar(theta_at_rebuild_);
  w.scalar(max_rho_);
  w.scalar(static_cast<std::uint64_t>(stale_queries()));
  return w.str();
}

void MeshDrumWall::restore_state(const std::string& bytes) {
  ByteReader r(bytes, "the drum mesh wall");
  const bool driven = r.scalar<std::uint8_t>() != 0;
  if (driven != (motion_.mode() == RotatingFrame::Mode::driven)) {
    throw InputError("checkpoint: the drum's motion mode differs from the configured one");
  }
  const double t = r.scalar<double>();
  const double theta = r.scalar<double>();
  const double omega = r.scalar<double>();
  motion_.set_state(t, theta, omega);
  r.array(offset_);
  r.array(ids_);
  r.array(centre0_);
  r.array(reach_);
  skin_ = r.scalar<double>();
  allowance_ = r.scalar<double>();
  theta_at_rebuild_ = r.scalar<double>();
  max_rho_ = r.scalar<double>();
  stale_.store(r.scalar<std::uint64_t>(), std::memory_order_relaxed);
  r.finish();
  const std::size_t ntri = mesh_->num_triangles();
  if (offset_.empty() || offset_.back() != ids_.size() || centre0_.size() + 1 != offset_.size() ||
      reach_.size() != centre0_.size()) {
    throw InputError("checkpoint: the drum's contact cache is inconsistent");
  }
  for (const auto id : ids_) {
    if (id >= ntri) throw InputError("checkpoint: the drum's contact cache names no triangle");
  }
  // The distances from centre0 to the cached triangles, as rebuild() found them (same
  // arithmetic), and so the nearest-first order (a file of an earlier build may list a
  // cache in id order).
  dist_.assign(ids_.size(), 0.0f);
  std::vector<std::uint32_t> again, ids;
  std::vector<double> distances;
  std::vector<float> dist;
  for (std::size_t i = 0; i < centre0_.size(); ++i) {
    if (offset_[i + 1] == offset_[i]) continue;
    // filter_candidates wants ascending ids.
    again.assign(ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i]),
                 ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i + 1]));
    std::sort(again.begin(), again.end());
    bvh_->filter_candidates(centre0_[i], 0.0, std::numeric_limits<double>::max(), again.data(),
                            again.size(), ids, &distances);
    if (ids.size() != again.size()) {
      throw InputError("checkpoint: the drum's contact cache is inconsistent");
    }
    dist.clear();
    again.clear();
    append_by_distance(ids, distances, again, dist);
    std::copy(again.begin(), again.end(), ids_.begin() + static_cast<std::ptrdiff_t>(offset_[i]));
    std::copy(dist.begin(), dist.end(), dist_.begin() + static_cast<std::ptrdiff_t>(offset_[i]));
  }
}

// --- the mill ---------------------------------------------------------------------------------

void Mill::save_state(io::CheckpointFile& f) const {
  if (!filled_) throw InputError("checkpoint: the mill has not been filled");
  sim_->save_state(f);
  f.put_u64("mill.format", kStateFormat);
  f.put_u64("mill.driven", frame_.mode() == RotatingFrame::Mode::driven ? 1 : 0);
  f.put_f64("mill.frame.time", frame_.time());
  f.put_f64("mill.frame.angle", frame_.angle());
  f.put_f64("mill.frame.omega", frame_.omega());
  f.put_f64("mill.t0", t0_);
  f.put_string("mill.fill.method", report_.method);
  f.put_u64("mill.fill.inserted", report_.inserted);
  f.put_f64("mill.fill.settle_time_s", report_.settle_time_s);
  f.put_f64("mill.fill.kinetic_energy_j", report_.kinetic_energy_j);
  f.put_u64("mill.fill.settled", report_.settled ? 1 : 0);
  f.put_u64("mill.fill.steps", report_.steps);
  f.put_u64("mill.stale_total", stale_total_);
  f.put_u64("mill.queries_total", queries_total_);
  f.put_u64("mill.stale_rebuilds", stale_rebuilds_);
  f.put_u64("mill.stale_seen", stale_seen_);
}

void Mill::restore_state(const io::CheckpointFile& f) {
  if (filled_) throw InputError("checkpoint: restore into a mill that was already filled");
  if (!supported_format(f.get_u64("mill.format"))) {
    throw InputError("checkpoint: mill state format " + std::to_string(f.get_u64("mill.format")) +
                     " is not one of the supported 1 and " + std::to_string(kStateFormat));
  }
  sim_->restore_state(f);
  const bool driven = f.get_u64("mill.driven") != 0;
  frame_ = driven ? RotatingFrame() : RotatingFrame(spec_.speed);
  frame_.set_state(f.get_f64("mill.frame.time"), f.get_f64("mill.frame.angle"),
                   f.get_f64("mill.frame.omega"));
  spec_.driven = driven;
  t0_ = f.get_f64("mill.t0");
  report_.method = f.get("mill.fill.method");
  report_.inserted = f.get_u64("mill.fill.inserted");
  report_.settle_time_s = f.get_f64("mill.fill.settle_time_s");
  report_.kinetic_energy_j = f.get_f64("mill.fill.kinetic_energy_j");
  report_.settled = f.get_u64("mill.fill.settled") != 0;
  report_.steps = f.get_u64("mill.fill.steps");
  stale_total_ = f.get_u64("mill.stale_total");
  queries_total_ = f.get_u64("mill.queries_total");
  stale_rebuilds_ = f.get_u64("mill.stale_rebuilds");
  stale_seen_ = f.get_u64("mill.stale_seen");
  if (report_.inserted != sim_->particles().size()) {
    throw InputError("checkpoint: the charge does not match the configured mill");
  }
  plate_omega_ = frame_.omega();  // the cylinder's end plates follow the frame (set each step)
  filled_ = true;
  rotating_ = true;
}

}  // namespace sagmill::dem
