// The mill: its drum walls in the engine (mesh, or cylinder and end plates, all reading the
// mill's DrumMotion), the pre-force hook that turns the drum, the run, and the measurements.
// Reading the config: mill_spec.cpp; filling: mill_fill.cpp; checkpoints: mill_checkpoint.cpp.
#include "sagmill/dem/drum/mill.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sagmill/dem/drum/cylinder_wall.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/dem/engine/skin.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNominalPacking = 0.6;

// The slice settings, before simulated_drum() and simulated_charge() read them.
void check_slice(const MillSpec& spec) {
  if (spec.periodic && !spec.slice) {
    throw InputError("mill: periodic = true needs a slice (slice = true, slice_length_m)");
  }
  if (spec.slice && spec.mesh_imported) {
    throw InputError("mill: a slice needs the generated drum, not an imported mesh");
  }
  if (spec.slice && !(spec.slice_length_m > 0.0 && spec.slice_length_m <= spec.drum.length_m)) {
    throw InputError("mill: slice_length_m must lie in (0, drum length " +
                     std::to_string(spec.drum.length_m) + " m], got " +
                     std::to_string(spec.slice_length_m));
  }
}

// What the mill simulates: the charge q in the drum d (periodic in z over [0, d.length_m)).
void check_simulated(const MillSpec& spec, const ChargeSpec& q, const DrumParameters& d,
                     bool periodic) {
  if (q.ore_count + q.ball_count == 0) throw InputError("mill: the charge is empty");
  if (q.ore_count > 0 && !(q.ore_diameter_m > 0.0 && std::isfinite(q.ore_diameter_m))) {
    throw InputError("mill: ore diameter must be positive and finite");
  }
  if (q.ore_count > 0 && q.ore_diameter_max_m != 0.0 &&
      !(q.ore_diameter_max_m > q.ore_diameter_m && std::isfinite(q.ore_diameter_max_m))) {
    throw InputError(
        "mill: the largest ore diameter of a size distribution must exceed the "
        "smallest (ore_diameter_m) and be finite, or be 0 for ore of one size");
  }
  if (q.ore_polydisperse() && !(q.ore_size_exponent > 0.0 && q.ore_size_exponent <= 20.0)) {
    throw InputError("mill: the ore size distribution's exponent must lie in (0, 20]");
  }
  if (q.ball_count > 0 && !(q.ball_diameter_m > 0.0 && std::isfinite(q.ball_diameter_m))) {
    throw InputError("mill: ball diameter must be positive and finite");
  }
  if (q.fill_method != "packing" && q.fill_method != "factory") {
    throw InputError("mill: fill method must be \"packing\" or \"factory\", got \"" +
                     q.fill_method + "\"");
  }
  if (spec.wall_type != "mesh" && spec.wall_type != "cylinder") {
    throw InputError("mill: wall type must be \"mesh\" or \"cylinder\", got \"" + spec.wall_type +
                     "\"");
  }
  d.validate("mill drum");
  if (periodic) {
    // The engine needs 3 grid cells of (largest diameter + skin) over the period.
    const double dmax = q.largest_diameter_m();
    const double skin = effective_skin(spec.simulation, dmax);
    if (!periodic_period_fits(d.length_m, dmax, skin)) {
      std::ostringstream m;
      m << "mill: a periodic slice of length_m = " << d.length_m << " m is shorter than "
        << kPeriodicMinCells << " neighbour-grid cells of largest diameter + skin = " << dmax
        << " + " << skin << " m; use length_m >= " << periodic_min_period(dmax, skin) << " m";
      throw InputError(m.str());
    }
  }
}

}  // namespace

Mill::Mill(const MillSpec& spec) : spec_(spec), motion_(std::make_shared<DrumMotion>()) {
  check_slice(spec_);
  drum_ = simulated_drum(spec_);
  charge_ = simulated_charge(spec_);
  check_simulated(spec_, charge_, drum_, periodic());

  SimulationSettings settings = spec_.simulation;
  if (periodic()) settings.periodic_z = {true, 0.0, drum_.length_m};
  sim_ = std::make_unique<Simulation>(settings, spec_.materials);
  ore_ = sim_->materials().id(spec_.ore_material);
  ball_ = sim_->materials().id(spec_.ball_material);
  liner_ = sim_->materials().id(spec_.liner_material);
  if (spec_.wall_type == "mesh") {
    add_mesh_wall();
  } else {
    add_cylinder_walls();
  }
  register_hook();  // the drum stays at rest (motion_) until fill() is done
  init_fill_report();
}

Mill::~Mill() = default;

void Mill::add_mesh_wall() {
  TriangleMesh mesh = spec_.mesh.empty() ? generate_drum_mesh(drum_) : spec_.mesh;
  if (spec_.mesh_imported) {
    double rmax = 0.0;
    for (const Vec3& v : mesh.vertices())
      rmax = std::max(rmax, std::hypot(v.x, v.y));
    double rmin = rmax;
    for (const Vec3& v : mesh.vertices()) {
      const double r = std::hypot(v.x, v.y);
      if (r > 0.5 * rmax) rmin = std::min(rmin, r);
    }
    radius_ = rmax;
    inner_radius_ = rmin;
    length_ = mesh.bounds().extent().z;
    volume_ = mesh.is_closed() ? std::abs(mesh.signed_volume()) : kPi * rmax * rmax * length_;
  } else {
    radius_ = 0.5 * drum_.diameter_m;
    inner_radius_ = drum_.lifters.count > 0 ? radius_ - drum_.lifters.height_m : radius_;
    length_ = drum_.length_m;
    volume_ = drum_volume(drum_);  // of [0, L]: a periodic slice's overhang is not in it
  }
  // The engine's skin, as Simulation::initialize will pick it.
  const double skin = effective_skin(spec_.simulation, charge_.largest_diameter_m());
  MeshDrumWallOptions options;
  options.rotation_allowance_m = std::max(0.0, spec_.rotation_allowance_skins) * skin;
  auto wall = std::make_unique<MeshDrumWall>(std::move(mesh), motion_, liner_, options);
  mesh_wall_ = wall.get();
  wall_index_ = sim_->add_wall(std::move(wall));
}

void Mill::add_cylinder_walls() {
  radius_ = inner_radius_ = 0.5 * drum_.diameter_m;
  length_ = drum_.length_m;
  volume_ = kPi * radius_ * radius_ * length_;
  wall_index_ = sim_->add_wall(std::make_unique<CylinderWall>(radius_, liner_, motion_));
  if (drum_.end_walls) {  // (never for a periodic slice)
    sim_->add_wall(std::make_unique<EndPlate>(0.0, 1.0, radius_, liner_, motion_));
    sim_->add_wall(std::make_unique<EndPlate>(length_, -1.0, radius_, liner_, motion_));
  }
}

void Mill::init_fill_report() {
  const ChargeSpec& q = charge_;
  const std::vector<double> d = charge_diameters();
  double solid = 0.0, mass = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double v = kPi * d[k] * d[k] * d[k] / 6.0;
    solid += v;
    mass += v * sim_->materials()[k < q.ore_count ? ore_ : ball_].density;
  }
  report_.method = q.fill_method;
  report_.ore_count = q.ore_count;
  report_.ball_count = q.ball_count;
  report_.drum_volume_m3 = volume_;
  report_.solid_volume_m3 = solid;
  report_.solid_fraction = solid / volume_;
  report_.bulk_fraction = solid / kNominalPacking / volume_;
  report_.charge_mass_kg = mass;
  report_.slice = spec_.slice;
  report_.periodic = periodic();
  report_.length_m = length_;
  report_.full_drum_length_m = spec_.slice ? spec_.drum.length_m : length_;
  report_.full_ore_count = spec_.charge.ore_count;
  report_.full_ball_count = spec_.charge.ball_count;
  report_.full_drum_factor = spec_.slice ? spec_.drum.length_m / length_ : 1.0;
  if (report_.bulk_fraction > 1.0) {
    refuse("its bulk volume exceeds the drum volume");
  }
}

void Mill::set_control_hook(std::function<void(Mill&, double t)> hook) {
  control_ = std::move(hook);
  register_hook();
}

void Mill::register_hook() {
  // The mill's own hook reads only the walls and the time; a caller's control hook may read
  // anything, and then the engine keeps the particle arrays current every step.
  sim_->set_pre_force_hook([this](Simulation&, double t) { hook(t); }, static_cast<bool>(control_));
}

void Mill::hook(double engine_time) {
  if (rotating_) {
    const double t = engine_time - t0_;
    motion_->advance_to(t);            // θ advances with the ω held over the last step
    if (control_) control_(*this, t);  // then the caller may pick ω for the next one
  }
  // The walls read motion_ themselves; what is left is the mesh cache's bookkeeping.
  if (mesh_wall_ != nullptr) {
    const std::size_t n = sim_->particle_count();
    const std::size_t stale = mesh_wall_->stale_queries();
    stale_total_ += stale >= stale_seen_ ? stale - stale_seen_ : stale;
    stale_seen_ = stale;
    if (rotating_) queries_total_ += n;
    if (static_cast<double>(stale) > spec_.stale_rebuild_fraction * static_cast<double>(n) ||
        mesh_wall_->needs_rebuild()) {
      sim_->request_rebuild();
      stale_seen_ = 0;  // the rebuild clears the wall's counter
      ++stale_rebuilds_;
    }
  }
}

void Mill::start_rotation() {
  t0_ = sim_->time();
  *motion_ = spec_.driven ? DrumMotion() : DrumMotion(spec_.speed);
  if (spec_.driven) motion_->set_speed(spec_.speed.omega(0.0));
  rotating_ = true;
  stale_total_ = queries_total_ = stale_rebuilds_ = 0;
}

void Mill::advance(std::uint64_t steps) {
  if (!filled_) throw InputError("mill: call fill() before turning the drum");
  sim_->step(steps);
}

void Mill::rotate(double duration_s, double sample_every_s) {
  if (!filled_) throw InputError("mill: call fill() before turning the drum");
  if (!(duration_s >= 0.0) || !(sample_every_s > 0.0)) {
    throw InputError("mill: rotate needs a duration ≥ 0 and a positive sample interval");
  }
  // (initialize() again would force a rebuild and reorder: results would then depend on
  // how a run is cut into rotate() calls.)
  if (!(sim_->time_step() > 0.0)) sim_->initialize();
  const double dt = sim_->time_step();
  const auto every = std::max<std::uint64_t>(1, std::llround(sample_every_s / dt));
  const auto total = static_cast<std::uint64_t>(std::llround(duration_s / dt));
  for (std::uint64_t done = 0; done < total;) {
    const std::uint64_t n = std::min(every, total - done);
    sim_->step(n);
    done += n;
    history_.push_back(sample());
  }
}

void Mill::set_omega(double omega_rad_s) {
  motion_->set_speed(omega_rad_s);  // a scheduled drum becomes driven here
  spec_.driven = true;
}

double Mill::omega() const {
  return motion_->omega();
}
double Mill::drum_angle_rad() const {
  return motion_->angle();
}
double Mill::time_s() const {
  return rotating_ ? sim_->time() - t0_ : 0.0;
}

double Mill::drum_torque_z_n_m() const {
  double t = 0.0;  // the drum wall and, for the cylinder, its end plates
  for (std::size_t w = wall_index_; w < sim_->wall_count(); ++w)
    t -= sim_->wall_load(w).torque.z;
  return t;
}

double Mill::drum_power_w() const {
  return drum_torque_z_n_m() * omega();
}

double Mill::contact_power_w() const {
  double p = 0.0;
  for (std::size_t w = wall_index_; w < sim_->wall_count(); ++w)
    p += sim_->wall_load(w).power;
  return p;
}

double Mill::power_mismatch_w() const {
  return contact_power_w() - drum_power_w();
}

MillSample Mill::sample() const {
  MillSample s;
  s.time_s = time_s();
  s.angle_rad = drum_angle_rad();
  s.omega_rad_s = omega();
  s.torque_z_n_m = drum_torque_z_n_m();
  s.power_w = drum_power_w();
  s.kinetic_energy_j = sim_->kinetic_energy();
  return s;
}

ChargeState Mill::charge_state() const {
  const ParticleData& p = sim_->particles();
  ChargeState c;
  const std::size_t n = p.size();
  if (n == 0) return c;
  double m = 0.0, shell = 0.0, above = 0.0, over = 0.0, speed = 0.0;
  Vec3 cm;
  const double band = (radius_ - inner_radius_);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = p.position(i);
    m += p.mass[i];
    cm += p.mass[i] * x;
    const bool at_shell = std::hypot(x.x, x.y) > radius_ - band - 2.0 * p.radius[i];
    shell += at_shell ? 1.0 : 0.0;
    above += x.y > 0.0 ? 1.0 : 0.0;
    over += at_shell && x.y > 0.0 ? 1.0 : 0.0;
    speed += norm(p.velocity(i));
  }
  c.centre_of_mass = cm * (1.0 / m);
  c.fraction_at_shell = shell / n;
  c.fraction_above_axis = above / n;
  c.fraction_riding_over_top = over / n;
  c.mean_speed_m_s = speed / n;
  return c;
}

const TriangleMesh* Mill::mesh() const {
  return mesh_wall_ != nullptr ? &mesh_wall_->mesh() : nullptr;
}

}  // namespace sagmill::dem
