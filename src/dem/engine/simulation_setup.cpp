// Simulation set-up: the settings' validation and their reading from a config section,
// particles and walls, and initialize() (time step, skin, first list and forces).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/engine/simulation_impl.hpp"
#include "sagmill/dem/engine/skin.hpp"
#include "sagmill/dem/engine/time_step.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

using detail::finite;
using detail::fmt;

namespace {

void check_setting(bool ok, const std::string& what) {
  if (!ok) throw InputError("DEM settings: " + what);
}

}  // namespace

Simulation::Impl::Impl(Simulation& owner, SimulationSettings settings, MaterialTable materials)
    : self_(owner),
      settings_(std::move(settings)),
      materials_(std::move(materials)),
      model_(settings_.model) {
  const auto& s = settings_;
  check_setting(finite(s.gravity), "gravity must be finite");
  check_setting(
      std::isfinite(s.time_step) && s.time_step >= 0.0,
      "time_step must be >= 0 (0 picks it from the Rayleigh time), got " + fmt(s.time_step));
  check_setting(s.rayleigh_fraction > 0.0 && s.rayleigh_fraction <= 1.0,
                "rayleigh_fraction must lie in (0, 1], got " + fmt(s.rayleigh_fraction));
  check_setting(std::isfinite(s.skin) && s.skin >= 0.0, "skin must be >= 0, got " + fmt(s.skin));
  check_setting(s.skin_fraction > 0.0 && s.skin_fraction <= 10.0,
                "skin_fraction must lie in (0, 10], got " + fmt(s.skin_fraction));
  check_setting(s.reorder_every >= 0, "reorder_every must be >= 0");
  check_setting(s.max_overlap_fraction > 0.0 && s.max_overlap_fraction <= 1.0,
                "max_overlap_fraction must lie in (0, 1], got " + fmt(s.max_overlap_fraction));
  if (s.periodic_z.enabled) {
    check_setting(std::isfinite(s.periodic_z.lo) && std::isfinite(s.periodic_z.hi),
                  "periodic_z: lo and hi must be finite, got lo = " + fmt(s.periodic_z.lo) +
                      " m, hi = " + fmt(s.periodic_z.hi) + " m");
    check_setting(s.periodic_z.hi > s.periodic_z.lo,
                  "periodic_z: hi must exceed lo, got lo = " + fmt(s.periodic_z.lo) +
                      " m, hi = " + fmt(s.periodic_z.hi) + " m");
  }
}

std::uint64_t Simulation::Impl::add_particle(const ParticleSpec& spec) {
  if (!(spec.radius > 0.0) || !std::isfinite(spec.radius)) {
    throw InputError("particle: radius must be positive and finite, got " + fmt(spec.radius));
  }
  if (!finite(spec.position) || !finite(spec.velocity) || !finite(spec.angular_velocity)) {
    throw InputError("particle: position, velocity and angular velocity must be finite");
  }
  const Material& m = materials_[spec.material];  // InputError for an unknown id
  const double mass = m.density * (4.0 / 3.0) * M_PI * spec.radius * spec.radius * spec.radius;
  const std::uint64_t id = index_of_id_.size();
  index_of_id_.push_back(p_.size());
  p_.push_back(spec.position, spec.velocity, spec.angular_velocity, spec.radius, mass,
               0.4 * mass * spec.radius * spec.radius, spec.material, id);
  initialized_ = false;
  return id;
}

std::size_t Simulation::Impl::add_wall(std::unique_ptr<Wall> wall) {
  if (!wall) throw InputError("add_wall: null wall");
  walls_.push_back(std::move(wall));
  wall_loads_.emplace_back();
  initialized_ = false;
  return walls_.size() - 1;
}

void Simulation::Impl::set_particle_state(std::uint64_t id, const Vec3& position,
                                          const Vec3& velocity, const Vec3& angular_velocity) {
  if (id >= index_of_id_.size()) throw InputError("no particle with id " + std::to_string(id));
  const std::size_t i = index_of_id_[id];
  p_.x[i] = position.x, p_.y[i] = position.y, p_.z[i] = position.z;
  p_.vx[i] = velocity.x, p_.vy[i] = velocity.y, p_.vz[i] = velocity.z;
  p_.wx[i] = angular_velocity.x, p_.wy[i] = angular_velocity.y, p_.wz[i] = angular_velocity.z;
  rebuild_requested_ = true;
  initialized_ = false;
}

void Simulation::Impl::ensure_scratch() {
  // The caller may have raised the thread count since the last pass.
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  while (scratch_.size() < threads)
    scratch_.push_back(std::make_unique<Scratch>());
}

void Simulation::Impl::initialize() {
  if (materials_.size() == 0) throw InputError("DEM: no materials defined");
  model_.init(materials_);
  check_wall_materials();
  // Rayleigh time of the smallest, stiffest particle.
  rayleigh_time_ = std::numeric_limits<double>::infinity();
  std::size_t critical = 0;
  double rmax = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const Material& m = materials_[p_.material[i]];
    const double tr = dem::rayleigh_time(p_.radius[i], m.density, m.shear_modulus, m.poisson);
    if (tr < rayleigh_time_) rayleigh_time_ = tr, critical = i;
    rmax = std::max(rmax, p_.radius[i]);
  }
  const double limit = settings_.rayleigh_fraction * rayleigh_time_;
  if (settings_.time_step == 0.0) {
    if (p_.size() == 0) throw InputError("DEM: no particles, so no time step can be derived");
    dt_ = limit;
  } else {
    dt_ = settings_.time_step;
    if (dt_ > limit && !settings_.force_time_step) {
      throw InputError("DEM: time step " + fmt(dt_) + " s exceeds the stability limit " +
                       fmt(limit) + " s (" + fmt(100.0 * settings_.rayleigh_fraction) +
                       " % of the Rayleigh time " + fmt(rayleigh_time_) + " s of particle id " +
                       std::to_string(p_.id[critical]) + "); use a step <= " + fmt(limit) +
                       " s or set force_time_step");
    }
  }
  skin_ = effective_skin(settings_, 2.0 * rmax);
  if (settings_.periodic_z.enabled) {
    const double cell = 2.0 * rmax + skin_, period = settings_.periodic_z.period();
    check_setting(periodic_period_fits(period, 2.0 * rmax, skin_),
                  "periodic_z: the period hi - lo = " + fmt(period) +
                      " m must hold at least 3 neighbour-grid cells of 2 r_max + skin = " +
                      fmt(cell) + " m (r_max " + fmt(rmax) + " m, skin " + fmt(skin_) +
                      " m), i.e. be >= " + fmt(periodic_min_period(2.0 * rmax, skin_)) + " m");
  }
  nl_.set_periodic_z(settings_.periodic_z);
  // Particles appended since the last build keep no wall history yet.
  if (wall_offsets_.empty()) wall_offsets_.assign(1, 0);
  wall_offsets_.resize(p_.size() + 1, wall_offsets_.back());
  ensure_scratch();
  pack_all();
  nl_.set_rolling_history(model_.rolling() == RollingKind::epsd);
  rebuild(settings_.reorder_every > 0);
  compute_forces(0.0, 0.0, false);
  initialized_ = true;
}

void Simulation::Impl::check_wall_materials() const {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const int m = walls_[w]->material();
    if (m < 0 || static_cast<std::size_t>(m) >= materials_.size()) {
      throw InputError("wall " + std::to_string(w) + ": material id " + std::to_string(m) +
                       " is not defined");
    }
  }
}

SimulationSettings read_simulation_settings(const io::ConfigSection& s) {
  SimulationSettings out;
  const auto g = s.get_double_array("gravity_m_s2", {0.0, -analytic::kStandardGravity, 0.0});
  if (g.size() != 3) {
    throw InputError(s.where("gravity_m_s2") + ": needs 3 numbers (x, y, z), got " +
                     std::to_string(g.size()));
  }
  out.gravity = {g[0], g[1], g[2]};
  out.time_step = s.get_double("time_step_s", 0.0, io::Range::non_negative());
  out.rayleigh_fraction = s.get_double("rayleigh_fraction", 0.2, {0.0, 1.0, true, false});
  out.force_time_step = s.get_bool("force_time_step", false);
  out.skin = s.get_double("skin_m", 0.0, io::Range::non_negative());
  out.skin_fraction = s.get_double("skin_fraction", 0.1, {0.0, 10.0, true, false});
  out.reorder_every = static_cast<int>(s.get_int("reorder_every", 10, 0, 1000000));
  out.max_overlap_fraction = s.get_double("max_overlap_fraction", 0.4, {0.0, 1.0, true, false});
  const auto m = s.section("model");
  out.model.normal = m.get_string("normal", "hertz", {"hertz"});
  out.model.damping = m.get_string("damping", "restitution", {"restitution", "none"});
  out.model.tangential = m.get_string("tangential", "mindlin", {"mindlin", "none"});
  out.model.rolling = m.get_string("rolling", "cdt", {"none", "cdt", "epsd"});
  return out;
}

}  // namespace sagmill::dem
