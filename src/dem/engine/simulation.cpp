// The Simulation API: each call forwards to the private implementation
// (simulation_impl.hpp), and the accessors of the particle state check the hook contract.
#include "sagmill/dem/engine/simulation.hpp"

#include "dem/engine/simulation_impl.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

Simulation::Simulation(SimulationSettings settings, MaterialTable materials)
    : impl_(std::make_unique<Impl>(*this, std::move(settings), std::move(materials))) {}

Simulation::~Simulation() = default;

// Why a check and not a sync: inside a step(n) call with a hook that promised not to read
// the particles, the integrator stores positions, velocities, forces and torques only in
// its packed copies, and the forces and torques nowhere else at all (the lazy pass never
// writes the totals), so a syncing accessor could restore x, v and ω but would still hand
// out stale forces, and would add a pass over the whole charge per call to a loop built to
// avoid that pass. A broken promise is a programming error: it fails loudly, in every build,
// for the price of one predictable branch per call (none of these is called in a hot loop).
const ParticleData& Simulation::Impl::current_particles(const char* what) const {
  if (soa_stale_) {
    throw SimulationError(std::string("Simulation::") + what +
                          " called inside a pre-force hook registered with reads_particles = "
                          "false: the particle arrays lag the engine's packed state there. "
                          "Register the hook with reads_particles = true, or use "
                          "particle_count()");
  }
  return p_;
}

// --- set-up ---------------------------------------------------------------------------
int Simulation::add_material(const Material& m) {
  return impl_->materials_.add(m);
}
void Simulation::set_interaction(int a, int b, const Interaction& i) {
  impl_->materials_.set_interaction(a, b, i);
}
const MaterialTable& Simulation::materials() const {
  return impl_->materials_;
}
std::uint64_t Simulation::add_particle(const ParticleSpec& p) {
  return impl_->add_particle(p);
}
std::size_t Simulation::add_wall(std::unique_ptr<Wall> wall) {
  return impl_->add_wall(std::move(wall));
}
Wall& Simulation::wall(std::size_t index) {
  return *impl_->walls_.at(index);
}
std::size_t Simulation::wall_count() const {
  return impl_->walls_.size();
}
void Simulation::set_pre_force_hook(std::function<void(Simulation&, double t)> hook,
                                    bool reads_particles) {
  impl_->hook_ = std::move(hook);
  impl_->hook_reads_particles_ = reads_particles;
}
void Simulation::initialize() {
  impl_->initialize();
}
void Simulation::step(std::uint64_t n) {
  impl_->step(n);
}
void Simulation::request_rebuild() {
  impl_->rebuild_requested_ = true;
}

// --- state ----------------------------------------------------------------------------
const ParticleData& Simulation::particles() const {
  return impl_->current_particles("particles()");
}
std::size_t Simulation::particle_count() const {
  return impl_->p_.size();
}
std::size_t Simulation::index_of(std::uint64_t id) const {
  return impl_->index_of_id_.at(id);
}
void Simulation::set_particle_state(std::uint64_t id, const Vec3& position, const Vec3& velocity,
                                    const Vec3& angular_velocity) {
  impl_->current_particles("set_particle_state()");
  impl_->set_particle_state(id, position, velocity, angular_velocity);
}
double Simulation::time() const {
  return impl_->time_;
}
std::uint64_t Simulation::step_count() const {
  return impl_->step_;
}
double Simulation::time_step() const {
  return impl_->dt_;
}
double Simulation::rayleigh_time() const {
  return impl_->rayleigh_time_;
}
double Simulation::skin() const {
  return impl_->skin_;
}
const SimulationSettings& Simulation::settings() const {
  return impl_->settings_;
}
const ContactModel& Simulation::contact_model() const {
  return impl_->model_;
}

// --- measurements (simulation_measure.cpp) ------------------------------------------------
const WallLoad& Simulation::wall_load(std::size_t index) const {
  return impl_->wall_loads_.at(index);
}
double Simulation::potential_energy() const {
  impl_->current_particles("potential_energy()");
  return impl_->potential_energy();
}
std::size_t Simulation::pair_contact_count() const {
  return impl_->pair_contacts_;
}
std::size_t Simulation::wall_contact_count() const {
  return impl_->wall_entries_.size();
}
std::size_t Simulation::neighbor_rebuilds() const {
  return impl_->rebuilds_;
}
const PhaseTimes& Simulation::phase_times() const {
  return impl_->phase_times_;
}
std::size_t Simulation::reorders() const {
  return impl_->reorders_;
}
const NeighborList& Simulation::neighbor_list() const {
  return impl_->nl_;
}
std::size_t Simulation::memory_bytes() const {
  return impl_->memory_bytes();
}
void Simulation::particle_contact_counts(std::vector<std::uint32_t>& out) const {
  impl_->particle_contact_counts(out);
}
void Simulation::particle_pair_contact_counts(std::vector<std::uint32_t>& out) const {
  impl_->particle_pair_contact_counts(out);
}
void Simulation::set_record_impacts(bool on) {
  impl_->record_impacts_ = on;
}

// --- checkpoints (simulation_checkpoint.cpp) -------------------------------------------------
void Simulation::save_state(io::CheckpointFile& file) const {
  impl_->current_particles("save_state()");
  impl_->save_state(file);
}
void Simulation::restore_state(const io::CheckpointFile& file, const StateBounds& bounds) {
  impl_->restore_state(file, bounds);
}

}  // namespace sagmill::dem
