#pragma once
// Simulation's private implementation: the particle state, its packed kernel copies, the
// neighbour list, the wall contact history, the per-chunk buffers of the parallel passes,
// and the passes themselves. The public header shows the API only; every pass is a member
// of Impl, so its loops reach the arrays as members of `this`, exactly as before the split
// (the one indirection, Simulation → Impl, is paid once per call of the API).
//
// Where each part lives (one concern per file):
//   simulation.cpp             the API: forwarding, and the checks of the hook contract
//   simulation_setup.cpp       settings validation, set-up, initialize(), config reading
//   simulation_step.cpp        step(n), the rebuild, packing, the force pass's frame
//   simulation_integrate.cpp   the gather and the integration of each chunk
//   simulation_pair_pass.cpp   the pair pass over the neighbour list
//   simulation_wall_pass.cpp   wall reach, wall contacts, the wall-entry bookkeeping
//   simulation_measure.cpp     energies, momentum, contact counts, memory, impacts
//   simulation_faults.cpp      the messages of a run that cannot go on
//   simulation_checkpoint.cpp  save_state / restore_state
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dem/engine/parallel.hpp"
#include "sagmill/dem/contact/contact_model.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/engine/huge_page_allocator.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#include "sagmill/dem/engine/simulation.hpp"

namespace sagmill::dem {

namespace detail {

inline bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
// Six significant digits, for messages (simulation_faults.cpp).
std::string fmt(const Vec3& v);
std::string fmt(double v);

}  // namespace detail

struct Simulation::Impl {
  Impl(Simulation& owner, SimulationSettings settings, MaterialTable materials);

  // Saved as raw bytes in checkpoints ("sim.wall_entries"): the layout is part of the file
  // format.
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
  struct Scratch {
    std::vector<WallContact> contacts;
    // Force and torque sums of the reaction block that this thread's pair pass is on: they
    // stay in cache, and only those of particles left to the gather go to memory.
    std::vector<double> sums = std::vector<double>(6 * NeighborList::kReactionBlock);
  };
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

  // --- the hook contract (simulation.cpp) ------------------------------------------------
  // The SoA arrays, SimulationError when they lag the packed state (inside a hook that
  // promised not to read them); `what` names the caller.
  const ParticleData& current_particles(const char* what) const;

  // --- set-up (simulation_setup.cpp) -----------------------------------------------------
  std::uint64_t add_particle(const ParticleSpec& spec);
  std::size_t add_wall(std::unique_ptr<Wall> wall);
  void set_particle_state(std::uint64_t id, const Vec3& position, const Vec3& velocity,
                          const Vec3& angular_velocity);
  void initialize();
  void check_wall_materials() const;
  void ensure_scratch();  // one Scratch per thread of the current team size

  // --- the step (simulation_step.cpp) ----------------------------------------------------
  void step(std::uint64_t n);
  void steps(std::uint64_t n);  // step()'s loop, without the exception guard
  void rebuild(bool reorder);
  void pack_all();
  // Copies the packed state back into the SoA arrays after steps that skipped it.
  void sync_soa();
  void compute_forces(double dt_history, double kick, bool drift);
  void check_faults();

  // --- the pair pass (simulation_pair_pass.cpp) ------------------------------------------
  template <RollingKind kRolling>
  void pair_forces(double dt_history, double kick, bool drift, bool lazy);
  template <RollingKind kRolling>
  std::size_t pair_chunk(std::size_t chunk, std::size_t begin, std::size_t end, double dt,
                         double* sum_base);
  template <RollingKind kRolling>
  void integrate_finished_block(std::size_t chunk, double dt, double kick, bool drift, bool lazy,
                                const double* sum_base);

  // --- the gather and the integration (simulation_integrate.cpp) -------------------------
  template <RollingKind kRolling>
  void gather_forces(double dt_history, double kick, bool drift, bool lazy);
  template <RollingKind kRolling, bool kDeferred>
  void integrate_chunk(std::size_t chunk, std::size_t begin, std::size_t end, double dt_history,
                       double kick, bool drift, bool lazy, const double* sums);

  // --- the wall pass (simulation_wall_pass.cpp) ------------------------------------------
  void update_wall_reach();
  // Moves the wall contact history along a reordering (new index k held old order_[k]).
  void reorder_wall_entries();
  template <RollingKind kRolling>
  void wall_forces(std::size_t chunk, std::size_t i, double dt_history, Scratch& sc, Vec3& f,
                   Vec3& t);
  void finish_wall_entries();
  /// The pair pass, its fault check and the gather, each timed into phase_times_.
  template <RollingKind R>
  void passes(double dt_history, double kick, bool drift, bool lazy);

  // --- faults (simulation_faults.cpp) ----------------------------------------------------
  void non_finite_fault(std::size_t chunk, std::size_t i, const Vec3& v, const Vec3& w);
  std::string where_when(std::size_t i) const;
  std::string overlap_fault(std::size_t i, const std::string& other, double overlap,
                            double radius) const;

  // --- measurements (simulation_measure.cpp) ---------------------------------------------
  double potential_energy() const;
  std::size_t memory_bytes() const;
  void particle_contact_counts(std::vector<std::uint32_t>& out) const;
  void particle_pair_contact_counts(std::vector<std::uint32_t>& out) const;

  // --- checkpoints (simulation_checkpoint.cpp) -------------------------------------------
  void save_state(io::CheckpointFile& file) const;
  void restore_state(const io::CheckpointFile& file, const StateBounds& bounds);

  Simulation& self_;  // what the hook is handed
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
  detail::ThreadSplit pair_split_, gather_split_;
  std::vector<double> chunk_moved2_;  // per chunk: largest squared move since the build

  bool initialized_ = false;
  bool soa_stale_ = false;  // x, v, w, f, t of p_ behind kpos_/kdyn_ (inside a step(n) call)
  bool rebuild_requested_ = false;
  double dt_ = 0.0;
  double rayleigh_time_ = 0.0;
  double skin_ = 0.0;
  double time_ = 0.0;
  std::uint64_t step_ = 0;
  std::size_t pair_contacts_ = 0;
  std::size_t rebuilds_ = 0;
  std::size_t reorders_ = 0;
  PhaseTimes phase_times_;
  int rebuilds_since_reorder_ = 0;
  std::uint64_t step_at_last_rebuild_ = 0;  // (memory policy of the list only)
  bool record_impacts_ = false;
  std::vector<std::vector<ImpactEvent>> impacts_;  // per chunk
};

}  // namespace sagmill::dem
