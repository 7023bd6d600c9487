#pragma once
// The DEM engine: spheres, walls, the Hertz–Mindlin contact law, a Verlet-list broad
// phase and velocity-Verlet integration, with results bit-identical for any number of
// OpenMP threads. The state and the passes live in a private implementation
// (src/dem/engine/simulation_impl.hpp); this header is the API.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/dem/contact/contact_model.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/engine/impact_event.hpp"
#include "sagmill/dem/engine/parallel_threshold.hpp"
#include "sagmill/dem/engine/particles.hpp"
#include "sagmill/dem/engine/periodic_z.hpp"
#include "sagmill/dem/engine/phase_times.hpp"
#include "sagmill/dem/engine/state_bounds.hpp"
#include "sagmill/dem/engine/wall.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::io {
class ConfigSection;
class CheckpointFile;
}  // namespace sagmill::io

namespace sagmill::dem {

class NeighborList;

struct SimulationSettings {
  /// m/s²; the toolkit's convention is gravity along -y, standard gravity by default (the
  /// one constant every part of sagmill uses, analytic::kStandardGravity).
  Vec3 gravity{0.0, -analytic::kStandardGravity, 0.0};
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
  int add_material(const Material& m);
  void set_interaction(int a, int b, const Interaction& i);
  const MaterialTable& materials() const;
  /// Adds a sphere of mass ρ 4/3 π R³; returns its stable id. InputError on a bad radius
  /// or material.
  std::uint64_t add_particle(const ParticleSpec& p);
  /// Returns the wall's index (its key in wall_load and in the contact history).
  std::size_t add_wall(std::unique_ptr<Wall> wall);
  Wall& wall(std::size_t index);
  std::size_t wall_count() const;
  /// Called once per step with the time at which forces are about to be evaluated,
  /// before the walls are posed: the place to drive ω(t) or other time-varying state.
  /// A hook that promises not to read the particle arrays (`reads_particles` false: it may
  /// look at particle_count(), the walls, the loads and the time) lets the steps inside one
  /// step(n) call skip storing the SoA state, as without a hook. The promise is checked:
  /// particles() and the measurements that read the particle state throw SimulationError
  /// when called from such a hook, whose arrays lag the engine's packed state.
  void set_pre_force_hook(std::function<void(Simulation&, double t)> hook,
                          bool reads_particles = true);

  /// Validates the model and parameters, fixes the time step and computes the forces of
  /// the initial state. Called by step() when needed; call it to get errors early.
  void initialize();
  /// Advances n steps. SimulationError on instability (which particle, where, when).
  void step(std::uint64_t n = 1);
  /// Forces a neighbour-list rebuild at the next step (e.g. after moving a wall far).
  void request_rebuild();

  // --- state -------------------------------------------------------------------------
  /// The particle arrays (positions, velocities, forces, ...), current between steps and
  /// inside a hook that reads particles. SimulationError inside a hook registered with
  /// `reads_particles` false (see set_pre_force_hook).
  const ParticleData& particles() const;
  /// Number of particles: valid at any time, also inside any hook.
  std::size_t particle_count() const;
  /// Current index of the particle with stable id `id`.
  std::size_t index_of(std::uint64_t id) const;
  /// Moves or re-launches a particle between steps (forces are recomputed).
  void set_particle_state(std::uint64_t id, const Vec3& position, const Vec3& velocity,
                          const Vec3& angular_velocity);
  double time() const;
  std::uint64_t step_count() const;
  double time_step() const;
  /// Smallest Rayleigh time over the particles (s).
  double rayleigh_time() const;
  double skin() const;
  const SimulationSettings& settings() const;
  const ContactModel& contact_model() const;

  // --- measurements (sums in a fixed particle/chunk order: thread-count independent) -
  const WallLoad& wall_load(std::size_t index) const;
  double translational_kinetic_energy() const;
  double rotational_kinetic_energy() const;
  double kinetic_energy() const {
    return translational_kinetic_energy() + rotational_kinetic_energy();
  }
  /// Gravitational (relative to the origin) plus Hertz elastic energy of the current
  /// overlaps (normal springs only).
  double potential_energy() const;
  Vec3 linear_momentum() const;
  std::size_t pair_contact_count() const;
  std::size_t wall_contact_count() const;
  std::size_t contact_count() const { return pair_contact_count() + wall_contact_count(); }
  std::size_t neighbor_rebuilds() const;
  std::size_t reorders() const;
  /// Wall-clock seconds per pass of the steps so far (timings, not results).
  const PhaseTimes& phase_times() const;
  /// The broad phase (sagmill/dem/engine/neighbor_list.hpp).
  const NeighborList& neighbor_list() const;
  /// Heap bytes of the particle arrays, neighbour list and wall history.
  std::size_t memory_bytes() const;
  /// Contacts (pairs and walls) of each particle at the last force pass, by index.
  void particle_contact_counts(std::vector<std::uint32_t>& out) const;
  /// The touching pairs alone of each particle at the last force pass, by index (a pair
  /// counts for both of its particles): particle_contact_counts() less the wall contacts.
  void particle_pair_contact_counts(std::vector<std::uint32_t>& out) const;
  /// Record every contact onset (off by default: it costs a branch per contact).
  void set_record_impacts(bool on);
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
  /// continues bit-identically. The file is untrusted input: InputError (naming the file,
  /// the section, the value and the bound) when it does not match this set-up or any part
  /// of the state is inconsistent or unphysical — a count beyond what its section holds,
  /// an index out of range, neighbour offsets that decrease, a radius, mass or inertia that
  /// no sphere has, a particle outside `bounds` or faster than its speed limit, a time step
  /// above the stability limit, a wall state its wall refuses (Wall::check_state). The whole
  /// state is checked before anything changes: a refused file leaves the simulation as it
  /// was.
  void restore_state(const io::CheckpointFile& file, const StateBounds& bounds = StateBounds{});

 private:
  /// The state and the passes (src/dem/engine/simulation_impl.hpp).
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sagmill::dem
