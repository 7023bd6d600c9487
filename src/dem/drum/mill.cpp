#include "sagmill/dem/drum/mill.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/engine/state_bytes.hpp"
#include "sagmill/dem/drum/mesh_drum_wall.hpp"
#include "sagmill/dem/engine/walls.hpp"
#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNominalPacking = 0.6;

// Portable, seeded random numbers (std:: distributions differ between libraries).
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * n); }

 private:
  std::uint64_t s_;
};

// The charge in a seeded random order: diameters d (ore first, then balls; shuffled in
// place) and the material of each.
std::vector<int> shuffled_kinds(std::vector<double>& d, std::size_t ore_count, int ore, int ball,
                                SplitMix& rng) {
  std::vector<int> kind(ore_count, ore);
  kind.resize(d.size(), ball);
  for (std::size_t k = d.size(); k > 1; --k) {
    const std::size_t j = rng.below(k);
    std::swap(d[k - 1], d[j]);
    std::swap(kind[k - 1], kind[j]);
  }
  return kind;
}

// A flat end plate of the cylinder drum, z = z0 with normal ±z into the drum, turning with
// the drum: wall velocity ω ẑ × r at the contact point.
class EndPlate : public Wall {
 public:
  EndPlate(double z0, double normal_z, double radius, int material, const double* omega)
      : z0_(z0), nz_(normal_z), radius_(radius), material_(material), omega_(omega) {}
  int material() const override { return material_; }
  void find_contacts(std::size_t, const Vec3& c, double r,
                     std::vector<WallContact>& out) const override {
    const double s = (c.z - z0_) * nz_;
    if (!(s < r) || !(s > -r) || std::hypot(c.x, c.y) > radius_) return;
    WallContact w;
    w.normal = {0.0, 0.0, nz_};
    w.point = {c.x, c.y, z0_};
    w.overlap = r - s;
    w.wall_velocity = {-*omega_ * c.y, *omega_ * c.x, 0.0};
    w.wall_angular_velocity = {0.0, 0.0, *omega_};
    out.push_back(w);
  }
  void mark_reachable(std::size_t n, const double* x, const double* y, const double* z,
                      const double* radius, double skin, std::uint8_t* reach) const override {
    for (std::size_t i = 0; i < n; ++i) {
      const double m = radius[i] + skin;
      if (std::abs(z[i] - z0_) < m && std::hypot(x[i], y[i]) < radius_ + m) reach[i] = 1;
    }
  }

 private:
  double z0_, nz_, radius_;
  int material_;
  const double* omega_;
};

std::string pct(double f) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * f << " %";
  return s.str();
}

}  // namespace

MillSpec read_mill_spec(const io::ConfigSection& root, const std::filesystem::path& base_dir) {
  MillSpec s;
  const io::ConfigSection drum = root.section("drum");
  s.wall_type = drum.get_string("wall", s.wall_type, {"mesh", "cylinder"});
  s.liner_material = drum.get_string("liner_material", s.liner_material);

  const io::ConfigSection slice = root.section("slice");
  s.slice = slice.get_bool("enabled", s.slice);
  s.slice_length_m = slice.get_double("length_m", s.slice_length_m, {0.0, 100.0, true, false});
  s.periodic = slice.get_bool("periodic", s.periodic);
  if (s.periodic && !s.slice) {
    throw InputError(slice.where("periodic") +
                     ": periodic = true is a property of a slice; set [slice] enabled = true "
                     "(and length_m) as well");
  }

  const bool imported = drum.section("mesh").has("file");
  s.drum = DrumParameters::from_config(drum);  // the full drum, also for a slice
  if (s.slice && imported) {
    throw InputError(slice.where("enabled") + ": a slice needs the generated drum, not " +
                     drum.where("mesh.file"));
  }
  if (s.slice && !(s.slice_length_m <= s.drum.length_m)) {
    throw InputError(slice.where("length_m") + " = " + std::to_string(s.slice_length_m) +
                     " m: a slice must not be longer than the drum (" + drum.where("length_m") +
                     " = " + std::to_string(s.drum.length_m) + " m)");
  }
  if (s.wall_type == "mesh") {
    if (imported) {
      s.mesh = load_drum_mesh(drum, base_dir);
      s.mesh_imported = true;
    }  // else generated below, once the charge and skin (a periodic overhang) are known
  } else if (imported) {
    throw InputError(drum.where("wall") + ": the analytic cylinder takes no mesh file");
  }

  if (root.has("materials_file")) {
    std::filesystem::path f = root.get_string("materials_file", "");
    if (f.is_relative()) f = base_dir / f;
    s.materials = load_materials(f);
  } else if (!root.section_array("material").empty()) {
    s.materials = read_materials(root);
  } else {
    s.materials = load_materials(io::find_data_file("materials/paper-table1.toml"));
  }

  const io::ConfigSection c = root.section("charge");
  ChargeSpec& q = s.charge;
  q.ore_count = static_cast<std::size_t>(c.get_int("ore_count", 10000, 0, 10000000));
  q.ore_diameter_m = 1e-3 * c.get_double("ore_size_mm", 75.0, {0.0, 2000.0, true, false});
  q.ball_count = static_cast<std::size_t>(c.get_int("ball_count", 0, 0, 10000000));
  q.ball_diameter_m = 1e-3 * c.get_double("ball_size_mm", 100.0, {0.0, 2000.0, true, false});
  if (q.ore_count + q.ball_count == 0) {
    throw InputError(c.where("ore_count") + ": the charge is empty (ore_count + ball_count = 0)");
  }
  q.fill_method = c.get_string("fill", q.fill_method, {"packing", "factory"});
  q.seed = static_cast<std::uint64_t>(c.get_int("seed", 1, 0));
  s.ore_material = c.get_string("ore_material", s.ore_material);
  s.ball_material = c.get_string("ball_material", s.ball_material);
  q.packing_gap_fraction =
      c.get_double("packing_gap", q.packing_gap_fraction, {0.0, 1.0, true, false});
  q.packing_jitter_fraction =
      c.get_double("packing_jitter", q.packing_jitter_fraction, {0.0, 1.0, false, true});
  q.factory_rate_per_s =
      c.get_double("factory_rate_per_s", q.factory_rate_per_s, io::Range::positive());
  q.factory_height_m = c.get_double("factory_height_m", q.factory_height_m, {0.0, 100.0});
  q.factory_speed_m_s = c.get_double("factory_speed_m_s", q.factory_speed_m_s, {0.0, 100.0});
  q.settle_ke_per_kg =
      c.get_double("settle_ke_j_per_kg", q.settle_ke_per_kg, io::Range::positive());
  q.settle_max_time_s = c.get_double("settle_max_s", q.settle_max_time_s, {0.0, 1e4});
  q.settle_min_time_s = c.get_double("settle_min_s", q.settle_min_time_s, {0.0, 1e4});

  const RotatingFrame frame = RotatingFrame::from_config(root.section("speed"));
  s.driven = frame.mode() == RotatingFrame::Mode::driven;
  s.speed = s.driven ? OmegaSchedule::constant(frame.omega()) : frame.schedule();

  const io::ConfigSection sim = root.section("simulation");
  s.simulation = read_simulation_settings(sim);
  if (!sim.has("skin_fraction") && !sim.has("skin_m")) {
    s.simulation.skin_fraction = mill_simulation_defaults().skin_fraction;
  }
  s.stale_rebuild_fraction =
      sim.get_double("stale_rebuild_fraction", s.stale_rebuild_fraction, {0.0, 1.0});
  s.rotation_allowance_skins =
      sim.get_double("rotation_allowance_skins", s.rotation_allowance_skins, {0.0, 100.0});
  if (s.slice) simulated_drum(s).validate(slice.where("length_m"));
  if (s.wall_type == "mesh" && !imported) s.mesh = generate_drum_mesh(simulated_drum(s));
  // Names must exist.
  (void)s.materials.id(s.ore_material);
  (void)s.materials.id(s.ball_material);
  (void)s.materials.id(s.liner_material);
  return s;
}

namespace {

double largest_diameter(const ChargeSpec& q) {
  return std::max(q.ore_count > 0 ? q.ore_diameter_m : 0.0,
                  q.ball_count > 0 ? q.ball_diameter_m : 0.0);
}

std::size_t slice_count(std::size_t full, double fraction) {
  if (full == 0) return 0;
  const auto n = static_cast<std::size_t>(std::llround(static_cast<double>(full) * fraction));
  return std::max<std::size_t>(1, n);
}

}  // namespace

ChargeSpec simulated_charge(const MillSpec& spec) {
  ChargeSpec q = spec.charge;
  if (!spec.slice) return q;
  const double fraction = spec.slice_length_m / spec.drum.length_m;
  q.ore_count = slice_count(q.ore_count, fraction);
  q.ball_count = slice_count(q.ball_count, fraction);
  return q;
}

DrumParameters simulated_drum(const MillSpec& spec) {
  DrumParameters d = spec.drum;
  if (!spec.slice) return d;
  d.length_m = spec.slice_length_m;
  double span = d.length_m;
  if (spec.periodic) {
    d.end_walls = false;
    // The engine's skin, as Simulation::initialize will pick it.
    const double dmax = largest_diameter(simulated_charge(spec));
    const double skin =
        spec.simulation.skin > 0.0 ? spec.simulation.skin : spec.simulation.skin_fraction * dmax;
    d.axial_overhang_m = std::max(spec.drum.axial_overhang_m, 0.5 * dmax + skin);
    span += 2.0 * d.axial_overhang_m;
  }
  // The full drum's axial segment length (the BVH and the wall cache see the same triangles).
  const double segments = spec.drum.axial_segments * span / spec.drum.length_m;
  d.axial_segments = std::max(1, static_cast<int>(std::ceil(segments - 1e-9)));
  return d;
}

Mill::Mill(const MillSpec& spec) : spec_(spec) {
  if (spec_.periodic && !spec_.slice) {
    throw InputError("mill: periodic = true needs a slice (slice = true, slice_length_m)");
  }
  if (spec_.slice && spec_.mesh_imported) {
    throw InputError("mill: a slice needs the generated drum, not an imported mesh");
  }
  if (spec_.slice && !(spec_.slice_length_m > 0.0 && spec_.slice_length_m <= spec_.drum.length_m)) {
    throw InputError("mill: slice_length_m must lie in (0, drum length " +
                     std::to_string(spec_.drum.length_m) + " m], got " +
                     std::to_string(spec_.slice_length_m));
  }
  drum_ = simulated_drum(spec_);
  charge_ = simulated_charge(spec_);
  const ChargeSpec& q = charge_;
  if (q.ore_count + q.ball_count == 0) throw InputError("mill: the charge is empty");
  if (q.ore_count > 0 && !(q.ore_diameter_m > 0.0 && std::isfinite(q.ore_diameter_m))) {
    throw InputError("mill: ore diameter must be positive and finite");
  }
  if (q.ball_count > 0 && !(q.ball_diameter_m > 0.0 && std::isfinite(q.ball_diameter_m))) {
    throw InputError("mill: ball diameter must be positive and finite");
  }
  if (q.fill_method != "packing" && q.fill_method != "factory") {
    throw InputError("mill: fill method must be \"packing\" or \"factory\", got \"" +
                     q.fill_method + "\"");
  }
  if (spec_.wall_type != "mesh" && spec_.wall_type != "cylinder") {
    throw InputError("mill: wall type must be \"mesh\" or \"cylinder\", got \"" + spec_.wall_type +
                     "\"");
  }
  drum_.validate("mill drum");
  if (periodic()) {
    // The engine needs 3 grid cells of (largest diameter + skin) over the period.
    const double dmax = largest_diameter(q);
    const double skin =
        spec_.simulation.skin > 0.0 ? spec_.simulation.skin : spec_.simulation.skin_fraction * dmax;
    if (!(drum_.length_m >= 3.0 * (dmax + skin))) {
      std::ostringstream m;
      m << "mill: a periodic slice of length_m = " << drum_.length_m
        << " m is shorter than 3 neighbour-grid cells of largest diameter + skin = " << dmax
        << " + " << skin << " m; use length_m >= " << 3.0 * (dmax + skin) << " m";
      throw InputError(m.str());
    }
  }

  SimulationSettings settings = spec_.simulation;
  if (periodic()) settings.periodic_z = {true, 0.0, drum_.length_m};
  sim_ = std::make_unique<Simulation>(settings, spec_.materials);
  ore_ = sim_->materials().id(spec_.ore_material);
  ball_ = sim_->materials().id(spec_.ball_material);
  liner_ = sim_->materials().id(spec_.liner_material);

  if (spec_.wall_type == "mesh") {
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
    const double dmax = largest_diameter(q);
    const double skin =
        spec_.simulation.skin > 0.0 ? spec_.simulation.skin : spec_.simulation.skin_fraction * dmax;
    MeshDrumWallOptions options;
    options.rotation_allowance_m = std::max(0.0, spec_.rotation_allowance_skins) * skin;
    auto wall = std::make_unique<MeshDrumWall>(std::move(mesh), RotatingFrame(), liner_, options);
    mesh_wall_ = wall.get();
    wall_index_ = sim_->add_wall(std::move(wall));
  } else {
    radius_ = inner_radius_ = 0.5 * drum_.diameter_m;
    length_ = drum_.length_m;
    volume_ = kPi * radius_ * radius_ * length_;
    auto wall = std::make_unique<CylinderWall>(radius_, liner_);
    cylinder_wall_ = wall.get();
    wall_index_ = sim_->add_wall(std::move(wall));
    if (drum_.end_walls) {  // (never for a periodic slice)
      sim_->add_wall(std::make_unique<EndPlate>(0.0, 1.0, radius_, liner_, &plate_omega_));
      sim_->add_wall(std::make_unique<EndPlate>(length_, -1.0, radius_, liner_, &plate_omega_));
    }
  }
  frame_ = RotatingFrame();  // at rest until fill() is done
  register_hook();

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

Mill::~Mill() = default;

std::vector<double> Mill::charge_diameters() const {
  std::vector<double> d(charge_.ore_count, charge_.ore_diameter_m);
  d.insert(d.end(), charge_.ball_count, charge_.ball_diameter_m);
  return d;
}

void Mill::refuse(const std::string& why) const {
  std::ostringstream s;
  s << "mill: the charge of " << charge_.ore_count << " ore × " << 1e3 * charge_.ore_diameter_m
    << " mm and " << charge_.ball_count << " balls × " << 1e3 * charge_.ball_diameter_m << " mm"
    << (spec_.slice ? " (the slice's share)" : "") << " cannot fit: " << why << " (solid fill "
    << pct(report_.solid_fraction) << ", bulk fill " << pct(report_.bulk_fraction) << " of "
    << volume_ << " m³)";
  throw InputError(s.str());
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
    frame_.set_time(t);                // θ advances with the ω held over the last step
    if (control_) control_(*this, t);  // then the caller may pick ω for the next one
  }
  if (mesh_wall_ != nullptr) {
    // The mill's frame is the master; the wall's own frame is driven and follows it.
    mesh_wall_->motion().set_state(engine_time, frame_.angle(), frame_.omega());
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
  } else if (cylinder_wall_ != nullptr) {
    cylinder_wall_->set_angular_velocity(frame_.omega());
    plate_omega_ = frame_.omega();
  }
}

void Mill::fill() {
  if (filled_) throw InputError("mill: fill() was already called");
  const double t_start = sim_->time();
  const std::uint64_t s0 = sim_->step_count();
  if (charge_.fill_method == "packing") {
    fill_packing();
  } else {
    fill_factory();
  }
  settle(t_start);
  report_.steps = sim_->step_count() - s0;
  report_.inserted = sim_->particles().size();
  filled_ = true;
  t0_ = sim_->time();
  frame_ = spec_.driven ? RotatingFrame() : RotatingFrame(spec_.speed);
  if (spec_.driven) frame_.set_omega(spec_.speed.omega(0.0));
  rotating_ = true;
  stale_total_ = queries_total_ = stale_rebuilds_ = 0;
}

void Mill::fill_packing() {
  const ChargeSpec& q = charge_;
  std::vector<double> d = charge_diameters();
  const double dmax = *std::max_element(d.begin(), d.end());
  const double gap = q.packing_gap_fraction * dmax;
  const double a = dmax + gap;  // lattice spacing
  const double jitter = 0.5 * q.packing_jitter_fraction * gap;
  // Sites inside the lifter-top circle, clear of the end walls by a margin.
  const double margin = 0.5 * gap;
  const double rho_max = inner_radius_ - 0.5 * dmax - margin - jitter;
  const double z_lo = 0.5 * dmax + margin + jitter, z_hi = length_ - 0.5 * dmax - margin - jitter;
  if (!(rho_max > 0.0) || !(z_hi >= z_lo || (periodic() && length_ >= a))) {
    refuse("the drum is smaller than one sphere");
  }
  struct Site {
    double x, y, z;
  };
  std::vector<Site> sites;
  const int nr = static_cast<int>(std::floor(rho_max / a));
  // A periodic slice: nz layers of spacing ℓ/nz >= a centred in [0, ℓ), so that the sites
  // are a clear gap apart across the boundary as well and (with the jitter < a/2) in [0, ℓ).
  const int nz = periodic() ? static_cast<int>(std::floor(length_ / a))
                            : static_cast<int>(std::floor((z_hi - z_lo) / a)) + 1;
  const double dz = periodic() ? length_ / nz : a;
  const double z0 = periodic() ? 0.5 * dz : z_lo;
  for (int iy = -nr; iy <= nr; ++iy) {
    for (int ix = -nr; ix <= nr; ++ix) {
      const double x = ix * a, y = iy * a;
      if (x * x + y * y > rho_max * rho_max) continue;
      for (int iz = 0; iz < nz; ++iz)
        sites.push_back({x, y, z0 + iz * dz});
    }
  }
  if (sites.size() < d.size()) {
    std::ostringstream s;
    s << "the packing lattice holds " << sites.size() << " spheres inside the lifter tops, "
      << d.size() << " requested";
    refuse(s.str());
  }
  // Bottom first (the loop order already sorts by y, then x, then z).
  SplitMix rng(q.seed);
  // Which sites get balls: a seeded shuffle of the kinds over the first d.size() sites.
  std::vector<int> kind = shuffled_kinds(d, q.ore_count, ore_, ball_, rng);
  for (std::size_t k = 0; k < d.size(); ++k) {
    const Site& s = sites[k];
    ParticleSpec p;
    p.position = {s.x + rng.uniform(-jitter, jitter), s.y + rng.uniform(-jitter, jitter),
                  s.z + rng.uniform(-jitter, jitter)};
    p.radius = 0.5 * d[k];
    p.material = kind[k];
    sim_->add_particle(p);
  }
}

void Mill::fill_factory() {
  const ChargeSpec& q = charge_;
  std::vector<double> d = charge_diameters();
  const double dmax = *std::max_element(d.begin(), d.end());
  SplitMix rng(q.seed);
  std::vector<int> kind = shuffled_kinds(d, q.ore_count, ore_, ball_, rng);
  const double margin = 0.05 * dmax;
  const double rho_max = inner_radius_ - 0.5 * dmax - margin;
  const double height = q.factory_height_m > 0.0 ? q.factory_height_m : 3.0 * dmax;
  const double y_hi = rho_max, y_lo = rho_max - height;
  // A periodic slice: anywhere in [0, ℓ), clearances by the minimum image in z.
  const bool wrap = periodic();
  const double z_lo = wrap ? 0.0 : 0.5 * dmax + margin;
  const double z_hi = wrap ? length_ : length_ - 0.5 * dmax - margin;
  auto image = [&](Vec3 e) {
    if (wrap) e.z -= length_ * std::round(e.z / length_);
    return e;
  };
  if (!(rho_max > 0.0) || !(z_hi > z_lo) || !(y_lo > -rho_max)) {
    refuse("the factory region near the roof is smaller than one sphere");
  }
  // Insert in batches every `interval` so that a batch falls clear (one diameter) before
  // the next one arrives in the same region; batch size from the rate.
  const double fall = std::sqrt(2.0 * (height + dmax) / 9.81);
  const double interval = fall;
  const std::size_t batch =
      std::max<std::size_t>(1, static_cast<std::size_t>(q.factory_rate_per_s * interval));
  std::size_t next = 0;
  int failed_rounds = 0;
  while (next < d.size()) {
    // Candidates: random points in the slab; accept those clear of every particle.
    const ParticleData& p = sim_->particles();
    std::vector<std::size_t> near;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.y[i] + p.radius[i] > y_lo - dmax) near.push_back(i);
    std::vector<ParticleSpec> placed;
    const std::size_t want = std::min(batch, d.size() - next);
    const std::size_t tries = 30 * want;
    for (std::size_t t = 0; t < tries && placed.size() < want; ++t) {
      const double r = 0.5 * d[next + placed.size()];
      Vec3 c{rng.uniform(-rho_max, rho_max), rng.uniform(y_lo, y_hi), rng.uniform(z_lo, z_hi)};
      if (c.x * c.x + c.y * c.y > (inner_radius_ - r - margin) * (inner_radius_ - r - margin)) {
        continue;
      }
      bool clear = true;
      for (const std::size_t i : near) {
        const Vec3 e = image(c - p.position(i));
        const double s = r + p.radius[i] + margin;
        if (dot(e, e) < s * s) {
          clear = false;
          break;
        }
      }
      for (const ParticleSpec& o : placed) {
        if (!clear) break;
        const Vec3 e = image(c - o.position);
        const double s = r + o.radius + margin;
        if (dot(e, e) < s * s) clear = false;
      }
      if (!clear) continue;
      ParticleSpec n;
      n.position = c;
      n.velocity = {0.0, -q.factory_speed_m_s, 0.0};
      n.radius = r;
      placed.push_back(n);
    }
    for (std::size_t k = 0; k < placed.size(); ++k) {
      placed[k].material = kind[next + k];
      sim_->add_particle(placed[k]);
    }
    next += placed.size();
    failed_rounds = placed.empty() ? failed_rounds + 1 : 0;
    if (failed_rounds > 50 || sim_->time() > 10.0 * charge_.settle_max_time_s + 60.0) {
      std::ostringstream s;
      s << "the factory placed " << next << " of " << d.size()
        << " spheres; the region near the roof stays full";
      refuse(s.str());
    }
    if (next < d.size() && next > 0) {
      sim_->initialize();
      const auto steps = static_cast<std::uint64_t>(std::ceil(interval / sim_->time_step()));
      sim_->step(steps);
    }
  }
}

void Mill::settle(double t_start) {
  const ChargeSpec& q = charge_;
  sim_->initialize();
  const double dt = sim_->time_step();
  const auto chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.05 / dt));
  const double t_min = sim_->time() + q.settle_min_time_s;
  const double t_max = sim_->time() + q.settle_max_time_s;
  report_.settled = false;
  while (true) {
    const double ke = sim_->kinetic_energy();
    if (sim_->time() >= t_min && ke < q.settle_ke_per_kg * report_.charge_mass_kg) {
      report_.settled = true;
      break;
    }
    if (sim_->time() >= t_max) break;
    sim_->step(chunk);
  }
  report_.kinetic_energy_j = sim_->kinetic_energy();
  report_.settle_time_s = sim_->time() - t_start;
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
  if (!std::isfinite(omega_rad_s)) throw InputError("mill: ω must be finite");
  if (frame_.mode() != RotatingFrame::Mode::driven) {
    RotatingFrame driven;
    driven.set_state(frame_.time(), frame_.angle(), omega_rad_s);
    frame_ = driven;
  }
  frame_.set_omega(omega_rad_s);
  spec_.driven = true;
}

double Mill::omega() const {
  return frame_.omega();
}
double Mill::drum_angle_rad() const {
  return frame_.angle();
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

// --- checkpoint ----------------------------------------------------------------

void Mill::save_state(io::CheckpointFile& f) const {
  if (!filled_) throw InputError("checkpoint: the mill has not been filled");
  sim_->save_state(f);
  f.put_u64("mill.format", detail::kStateFormat);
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
  if (!detail::supported_format(f.get_u64("mill.format"))) {
    throw InputError("checkpoint: mill state format " + std::to_string(f.get_u64("mill.format")) +
                     " is not one of the supported 1 and " + std::to_string(detail::kStateFormat));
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
