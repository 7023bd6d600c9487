#pragma once
// The DEM engine: spheres, walls, the Hertz–Mindlin contact law, a Verlet-list broad
// phase and velocity-Verlet integration, with results bit-identical for any number of
// OpenMP threads.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sagmill/dem/contact/contact_model.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/engine/impact_event.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/engine/parallel_threshold.hpp"
#include "sagmill/dem/engine/particles.hpp"
#include "sagmill/dem/engine/wall.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::io {
class ConfigSection;
class CheckpointFile;
}  // namespace sagmill::io

namespace sagmill::dem {
namespace detail {
struct ThreadSplit;
}

struct SimulationSettings {
  Vec3 gravity{0.0, -9.81, 0.0};  ///< m/s²; the toolkit's convention is gravity along -y
  /// Time step (s); 0 picks rayleigh_fraction × the smallest particle Rayleigh time.
  double time_step = 0.0;
  /// Default step and stability limit as a fraction of the Rayleigh time.
  double rayleigh_fraction = 0.2;
  /// Accept a time step above the limit (at the user's risk).
  bool force_time_step = false;
  /// Verlet skin (m); 0 picks skin_fraction × the largest diameter.
  double skin = 0.0;
  double skin_fraction = 0.1;
  /// Reorder particles along the cell order every this many list rebuilds (0: never).
  int reorder_every = 10;
  /// A contact overlap beyond this fraction of the smaller radius stops the run.
  double max_overlap_fraction = 0.4;
  ContactModelSpec model;
  /// Optional periodic boundary along z over [lo, hi) (an axially periodic drum slice):
  /// the broad phase wraps its z cells, the pair loop takes the minimum image of Δz, and
  /// positions are wrapped into [lo, hi) at every neighbour-list rebuild (in between they
  /// move continuously, so a particle may be up to about skin/2 outside). Needs lo < hi,
  /// both finite (checked by the constructor) and a period of at least 3 grid cells,
  /// hi − lo ≥ 3 (2 r_max + skin) (checked by initialize()). Not read from a config
  /// section: the mill turns it on for [slice] periodic = true.
  PeriodicZ periodic_z;
};

/// Reads the engine settings from a config section: time_step_s, rayleigh_fraction,
/// force_time_step, skin_m, skin_fraction, reorder_every, max_overlap_fraction,
/// gravity_m_s2 (3 numbers) and a [model] sub-table (normal, damping, tangential,
/// rolling). Every value is range-checked.
SimulationSettings read_simulation_settings(const io::ConfigSection& section);

/// A sphere to add.
struct ParticleSpec {
  Vec3 position;
  Vec3 velocity;
  Vec3 angular_velocity;
  double radius = 0.0;
  int material = 0;
};

/// Loads a wall carries, accumulated over its contacts in a fixed (particle) order.
struct WallLoad {
  Vec3 force;          ///< force the particles exert on the wall (N)
  Vec3 torque;         ///< torque of that force about the origin, plus rolling reactions (N m)
  double power = 0.0;  ///< Σ F_wall→particle · v_wall: power the wall puts into the charge (W)
  std::size_t contacts = 0;
};

class Simulation {
 public:
  explicit Simulation(SimulationSettings settings = {}, MaterialTable materials = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // --- set-up -------------------------------------------------------------------------
  int add_material(const Material& m) { return materials_.add(m); }
  void set_interaction(int a, int b, const Interaction& i) { materials_.set_interaction(a, b, i); }
  const MaterialTable& materials() const { return materials_; }
  /// Adds a sphere of mass ρ 4/3 π R³; returns its stable id. InputError on a bad radius
  /// or material.
  std::uint64_t add_particle(const ParticleSpec& p);
  /// Returns the wall's index (its key in wall_load and in the contact history).
  std::size_t add_wall(std::unique_ptr<Wall> wall);
  Wall& wall(std::size_t index) { return *walls_.at(index); }
  std::size_t wall_count() const { return walls_.size(); }
  /// Called once per step with the time at which forces are about to be evaluated,
  /// before the walls are posed: the place to drive ω(t) or other time-varying state.
  /// A hook that promises not to read the particle arrays (`reads_particles` false: it may
  /// look at the count, the walls and the time) lets the steps inside one step(n) call skip
  /// storing the SoA state, as without a hook.
  void set_pre_force_hook(std::function<void(Simulation&, double t)> hook,
                          bool reads_particles = true) {
    hook_ = std::move(hook);
    hook_reads_particles_ = reads_particles;
  }

  /// Validates the model and parameters, fixes the time step and computes the forces of
  /// the initial state. Called by step() when needed; call it to get errors early.
  void initialize();
  /// Advances n steps. SimulationError on instability (which particle, where, when).
  void step(std::uint64_t n = 1);
  /// Forces a neighbour-list rebuild at the next step (e.g. after moving a wall far).
  void request_rebuild() { rebuild_requested_ = true; }

  // --- state -------------------------------------------------------------------------
  const ParticleData& particles() const { return p_; }
  /// Current index of the particle with stable id `id`.
  std::size_t index_of(std::uint64_t id) const { return index_of_id_.at(id); }
  /// Moves or re-launches a particle between steps (forces are recomputed).
  void set_particle_state(std::uint64_t id, const Vec3& position, const Vec3& velocity,
                          const Vec3& angular_velocity);
  double time() const { return time_; }
  std::uint64_t step_count() const { return step_; }
  double time_step() const { return dt_; }
  /// Smallest Rayleigh time over the particles (s).
  double rayleigh_time() const { return rayleigh_time_; }
  double skin() const { return skin_; }
  const SimulationSettings& settings() const { return settings_; }
  const ContactModel& contact_model() const { return model_; }

  // --- measurements (sums in a fixed particle/chunk order: thread-count independent) -
  const WallLoad& wall_load(std::size_t index) const { return wall_loads_.at(index); }
  double translational_kinetic_energy() const;
  double rotational_kinetic_energy() const;
  double kinetic_energy() const {
    return translational_kinetic_energy() + rotational_kinetic_energy();
  }
  /// Gravitational (relative to the origin) plus Hertz elastic energy of the current
  /// overlaps (normal springs only).
  double potential_energy() const;
  Vec3 linear_momentum() const;
  std::size_t pair_contact_count() const { return pair_contacts_; }
  std::size_t wall_contact_count() const;
  std::size_t contact_count() const { return pair_contacts_ + wall_contact_count(); }
  std::size_t neighbor_rebuilds() const { return rebuilds_; }
  std::size_t reorders() const { return reorders_; }
  const NeighborList& neighbor_list() const { return nl_; }
  /// Heap bytes of the particle arrays, neighbour list and wall history.
  std::size_t memory_bytes() const;
  /// Contacts (pairs and walls) of each particle at the last force pass, by index.
  void particle_contact_counts(std::vector<std::uint32_t>& out) const;
  /// Record every contact onset (off by default: it costs a branch per contact).
  void set_record_impacts(bool on) { record_impacts_ = on; }
  /// Moves the impacts recorded since the last call into `out` (cleared first), in
  /// chunk order: the same sequence for any thread count.
  void take_impacts(std::vector<ImpactEvent>& out);

  // --- checkpoints (simulation_checkpoint.cpp) ------------------------------------------
  /// Adds the complete state between steps (particles in their current order, neighbour
  /// list with all pair history, reference positions, wall contact history, wall state,
  /// counters, time step) to `file` as sections named "sim.*".
  void save_state(io::CheckpointFile& file) const;
  /// Restores a state written by save_state into a Simulation built with the same
  /// settings, materials and walls (in the same order) but no particles; the run then
  /// continues bit-identically. InputError when the file does not match this set-up.
  void restore_state(const io::CheckpointFile& file);

 private:
  struct WallEntry {
    std::uint32_t wall;
    std::uint64_t feature;
    ContactHistory history;
    Vec3 force;   // on the particle
    Vec3 torque;  // on the wall, about the origin
    double power;
  };
  struct Fault {
    std::string what;
  };
  struct Scratch;
  // Copies of what the pair loop reads of a partner, packed so that a partner costs one
  // or two cache lines instead of one per SoA array; refreshed at every drift.
  struct alignas(32) KernelPos {
    double x, y, z, r;
  };
  struct alignas(64) KernelDyn {
    double vx, vy, vz, m, wx, wy, wz, inertia;
  };
  void pack(std::size_t i) {
    kpos_[i] = {p_.x[i], p_.y[i], p_.z[i], p_.radius[i]};
    kdyn_[i] = {p_.vx[i], p_.vy[i], p_.vz[i], p_.mass[i],
                p_.wx[i], p_.wy[i], p_.wz[i], p_.inertia[i]};
  }
  void pack_all();

  void check_wall_materials() const;  // simulation_checkpoint.cpp
  void rebuild(bool reorder);
  void update_wall_reach();
  // Copies the packed state back into the SoA arrays after steps that skipped it.
  void sync_soa();
  void compute_forces(double dt_history, double kick, bool drift);
  template <RollingKind kRolling>
  void pair_forces(double dt_history, double kick, bool drift, bool lazy);
  template <RollingKind kRolling>
  void gather_forces(double dt_history, double kick, bool drift, bool lazy);
  template <RollingKind kRolling, bool kDeferred>
  void integrate_chunk(std::size_t chunk, std::size_t begin, std::size_t end, double dt_history,
                       double kick, bool drift, bool lazy, const double* sums);
  template <RollingKind kRolling>
  void wall_forces(std::size_t chunk, std::size_t i, double dt_history, Scratch& sc, Vec3& f,
                   Vec3& t);
  void non_finite_fault(std::size_t chunk, std::size_t i, const Vec3& v, const Vec3& w);
  void finish_wall_entries();
  void check_faults();
  std::string where_when(std::size_t i) const;
  std::string overlap_fault(std::size_t i, const std::string& other, double overlap,
                            double radius) const;

  SimulationSettings settings_;
  MaterialTable materials_;
  ContactModel model_;
  ParticleData p_;
  std::vector<std::size_t> index_of_id_;
  std::vector<std::unique_ptr<Wall>> walls_;
  std::vector<WallLoad> wall_loads_;
  std::function<void(Simulation&, double)> hook_;
  bool hook_reads_particles_ = true;
  NeighborList nl_;
  HugeVector<KernelPos> kpos_;
  HugeVector<KernelDyn> kdyn_;
  // Pair sums of the particles whose integration waits for the whole pair pass (see
  // integrate_chunk); chunk c's are packed from index c * kChunk.
  HugeVector<PairReaction> deferred_sums_;
  std::vector<std::uint32_t> order_;
  // Wall contact history, CSR by particle index, and per-chunk output of the next step.
  std::vector<std::uint32_t> wall_offsets_;
  std::vector<WallEntry> wall_entries_;
  std::vector<std::uint32_t> wall_count_;
  // Per particle: bit w set when wall w (w < 64) may touch it before the next rebuild
  // (Wall::mark_reachable at the reference positions); walls from the 65th on are always
  // asked.
  std::vector<std::uint64_t> wall_reach_;
  std::vector<std::uint8_t> reach_scratch_;
  std::vector<std::size_t> chunk_reachable_;  // per chunk: spheres some wall can reach
  std::vector<std::vector<WallEntry>> wall_chunk_out_;
  std::vector<std::uint32_t> chunk_base_;  // first wall entry of each chunk
  std::vector<WallLoad> chunk_loads_;      // per chunk and wall: partial loads
  std::vector<std::unique_ptr<Scratch>> scratch_;
  std::vector<int> wall_material_;
  std::vector<Fault> faults_;  // per chunk: the first fault found in it
  std::vector<std::size_t> chunk_contacts_;
  std::vector<std::size_t> chunk_weight_contacts_;  // the previous pass's, for load balance
  // How the pair and gather passes split between threads (adapted from pass to pass).
  std::unique_ptr<detail::ThreadSplit> pair_split_, gather_split_;
  std::vector<double> chunk_moved2_;  // per chunk: largest squared move since the build

  bool initialized_ = false;
  bool soa_stale_ = false;  // x, v, w of p_ behind kpos_/kdyn_ (inside a step(n) call)
  bool rebuild_requested_ = false;
  double dt_ = 0.0;
  double rayleigh_time_ = 0.0;
  double skin_ = 0.0;
  double time_ = 0.0;
  std::uint64_t step_ = 0;
  std::size_t pair_contacts_ = 0;
  std::size_t rebuilds_ = 0;
  std::size_t reorders_ = 0;
  int rebuilds_since_reorder_ = 0;
  std::uint64_t step_at_last_rebuild_ = 0;  // (memory policy of the list only)
  bool record_impacts_ = false;
  std::vector<std::vector<ImpactEvent>> impacts_;  // per chunk
};

}  // namespace sagmill::dem
