// The mill's configuration: read_mill_spec (the config file's sections into a MillSpec)
// and what a slice simulates of it (simulated_drum, simulated_charge).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/engine/skin.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

std::string mm(double v) {
  std::ostringstream s;
  s << v << " mm";
  return s.str();
}

// [charge] into s.charge and the ore and ball material names.
void read_charge(const io::ConfigSection& c, MillSpec& s) {
  ChargeSpec& q = s.charge;
  q.ore_count = static_cast<std::size_t>(c.get_int("ore_count", 10000, 0, 10000000));
  q.ore_diameter_m = 1e-3 * c.get_double("ore_size_mm", 75.0, {0.0, 2000.0, true, false});
  // A size distribution from ore_size_mm to ore_size_max_mm; 0 (default): one size.
  const double max_mm = c.get_double("ore_size_max_mm", 0.0, {0.0, 2000.0});
  q.ore_size_exponent =
      c.get_double("ore_size_exponent", q.ore_size_exponent, {0.0, 20.0, true, false});
  if (max_mm != 0.0) {
    if (!(max_mm > 1e3 * q.ore_diameter_m)) {
      throw InputError(c.where("ore_size_max_mm") + ": the largest ore size (" + mm(max_mm) +
                       ") must exceed ore_size_mm (" + mm(1e3 * q.ore_diameter_m) +
                       "), the smallest; leave it out (or 0) for ore of one size");
    }
    q.ore_diameter_max_m = 1e-3 * max_mm;
  } else if (c.has("ore_size_exponent")) {
    throw InputError(c.where("ore_size_exponent") +
                     ": ore_size_exponent shapes a size distribution: give ore_size_max_mm too");
  }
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
}

std::size_t slice_count(std::size_t full, double fraction) {
  if (full == 0) return 0;
  const auto n = static_cast<std::size_t>(std::llround(static_cast<double>(full) * fraction));
  return std::max<std::size_t>(1, n);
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

  read_charge(root.section("charge"), s);

  const DrumMotion motion = DrumMotion::from_config(root.section("speed"));
  s.driven = motion.driven();
  s.speed = s.driven ? OmegaSchedule::constant(motion.omega()) : motion.schedule();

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
    const double dmax = simulated_charge(spec).largest_diameter_m();
    const double skin = effective_skin(spec.simulation, dmax);
    d.axial_overhang_m = std::max(spec.drum.axial_overhang_m, 0.5 * dmax + skin);
    span += 2.0 * d.axial_overhang_m;
  }
  // The full drum's axial segment length (the BVH and the wall cache see the same triangles).
  const double segments = spec.drum.axial_segments * span / spec.drum.length_m;
  d.axial_segments = std::max(1, static_cast<int>(std::ceil(segments - 1e-9)));
  return d;
}

}  // namespace sagmill::dem
