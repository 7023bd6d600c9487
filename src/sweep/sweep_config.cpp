#include "sagmill/sweep/sweep_config.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "sagmill/dem/measure/output_settings.hpp"
#include "sagmill/dem/measure/run_inputs.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::sweep {

namespace fs = std::filesystem;

namespace {

// An axis given as `values = [...]` or as `from`, `to`, `step` (inclusive of `to` within
// a millionth of a step, so 1.28 .. 1.64 by 0.005 has its 73 speeds).
std::vector<double> read_axis(const io::ConfigSection& s, const std::string& name,
                              io::Range range) {
  const bool list = s.has("values");
  const bool span = s.has("from") || s.has("to") || s.has("step");
  if (list == span) {
    throw InputError(s.where(list ? "values" : "from") +
                     ": give either values = [...] or "
                     "from, to and step for [" +
                     s.path() + "]");
  }
  std::vector<double> v;
  if (list) {
    v = s.get_double_array("values", {}, range);
    if (v.empty()) throw InputError(s.where("values") + ": the list is empty");
  } else {
    const double from = s.require_double("from", range);
    const double to = s.require_double("to", range);
    const double step = s.require_double("step", io::Range::positive());
    if (to < from) {
      throw InputError(s.where("to") + " = " + io::format_double(to) +
                       " lies below from = " + io::format_double(from));
    }
    const double n = std::floor((to - from) / step + 1e-6);
    if (n > 1e5) throw InputError(s.where("step") + ": more than 100,000 values");
    for (long k = 0; k <= static_cast<long>(n); ++k)
      v.push_back(from + static_cast<double>(k) * step);
  }
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    throw InputError(s.where(list ? "values" : "step") + ": " + name + " repeats a value");
  }
  return sorted;
}

double nonneg_double(const io::ConfigSection& s, const char* key, double fallback, io::Range r) {
  return s.get_double(key, fallback, r);
}

}  // namespace

double bed_depth_m(double radius_m, double bulk_fraction) {
  // Circular segment of depth h: A(h) = R² acos(1 − h/R) − (R − h) √(2Rh − h²), solved for
  // A = f π R² by bisection (A rises monotonically with h).
  const double f = std::clamp(bulk_fraction, 0.0, 1.0);
  const double R = radius_m;
  const double target = f * M_PI * R * R;
  double lo = 0.0, hi = 2.0 * R;
  for (int it = 0; it < 200; ++it) {
    const double h = 0.5 * (lo + hi);
    const double a =
        R * R * std::acos(1.0 - h / R) - (R - h) * std::sqrt(std::max(0.0, 2.0 * R * h - h * h));
    (a < target ? lo : hi) = h;
  }
  return 0.5 * (lo + hi);
}

SweepConfig read_sweep_config(const fs::path& path, const std::string& strategy_override) {
  SweepConfig c;
  c.source = path.string();
  c.text = io::read_file(path, 4u << 20);
  const io::Config cfg = io::Config::parse(c.text, c.source);
  const auto root = cfg.root();
  const fs::path dir = fs::absolute(path).parent_path();

  const auto dem_section = root.section("dem");
  if (!dem_section.has("config")) {
    throw InputError(dem_section.where("config") +
                     ": missing: the base sag_dem config (path relative to this file)");
  }
  fs::path base = dem_section.require_string("config");
  if (base.is_relative()) base = dir / base;
  c.base_config = base;
  try {
    c.base_text = io::read_file(base, 16u << 20);
  } catch (const InputError& e) {
    throw InputError(dem_section.where("config") + ": " + e.what());
  }
  std::string physics;  // what else the runs read: the materials file, an imported mesh
  {
    const io::Config base_cfg = io::Config::parse(c.base_text, base.string());
    const auto b = base_cfg.root();
    c.base_mill = dem::read_mill_spec(b, base.parent_path());
    if (c.base_mill.charge.ore_polydisperse()) {
      throw InputError(base.string() +
                       ": [charge] ore_size_max_mm gives the ore a size distribution, but the "
                       "sweep's particle size is one size per case ([sweep] sizes_mm); remove "
                       "it from the base config");
    }
    c.base_probes = dem::ProbeSettings::from_config(b.section("probes"));
    c.protocol = dem::RunProtocol::from_config(b);
    // The sweep writes no VTK, PNG or checkpoint of its own per run: [output] is read (so
    // a sag_dem config can be used as it is) and ignored.
    (void)dem::read_output_settings(b);
    base_cfg.reject_unknown_keys();
    c.protocol.validate(base.string());
    // The materials file and an imported drum mesh are part of the physics: hash them with
    // the configs, so an edited file makes a new sweep, never a silent continuation. The
    // list is the one sag_dem records (dem::mill_input_files): the materials text as such
    // (a sweep of a config with materials_file keeps the hash it had), the mesh by its hash.
    for (const auto& f : dem::mill_input_files(b, base.parent_path())) {
      if (f.role == "materials") {
        physics += "\n# materials\n" + io::read_file(f.path, 16u << 20);
      } else {
        physics += "\n# " + f.role + " " + f.hash;
      }
    }
  }

  const auto sw = root.section("sweep");
  c.strategy = sw.get_string("strategy", c.strategy, {"grid", "ladder", "search"});
  if (!strategy_override.empty()) {
    if (strategy_override != "grid" && strategy_override != "ladder" &&
        strategy_override != "search") {
      throw InputError("--strategy '" + strategy_override + "': allowed: grid, ladder, search");
    }
    c.strategy = strategy_override;
  }
  c.seed = static_cast<std::uint64_t>(sw.get_int("seed", 1, 0));
  c.sizes_mm = read_axis(sw.section("sizes_mm"), "sizes_mm", {0.0, 2000.0, true, false});
  const auto numbers = read_axis(sw.section("numbers"), "numbers", {1.0, 1e7});
  for (double n : numbers) {
    if (n != std::floor(n)) {
      throw InputError(sw.section("numbers").where("values") + ": " + io::format_double(n) +
                       " is not a whole number of particles");
    }
    c.numbers.push_back(static_cast<std::size_t>(n));
  }
  c.speeds_rad_s = read_axis(sw.section("speeds_rad_s"), "speeds_rad_s", {0.0, 100.0, true, false});
  if (c.speeds_rad_s.size() < 3) {
    throw InputError(sw.section("speeds_rad_s").where("values") +
                     ": at least 3 speeds are needed to locate a maximum");
  }

  const auto lad = root.section("ladder");
  c.ladder.spinup_s = nonneg_double(lad, "spinup_s", c.ladder.spinup_s, {0.0, 1e4});
  c.ladder.transient_s = nonneg_double(lad, "transient_s", c.ladder.transient_s, {0.0, 1e4});
  c.ladder.average_s = lad.get_double("average_s", c.ladder.average_s, {0.0, 1e4, true, false});

  const auto se = root.section("search");
  auto& s = c.search;
  s.coarse_step_rad_s =
      se.get_double("coarse_step_rad_s", s.coarse_step_rad_s, io::Range::positive());
  s.spinup_s = se.get_double("spinup_s", s.spinup_s, {0.0, 1e4});
  s.transient_s = se.get_double("transient_s", s.transient_s, {0.0, 1e4});
  s.coarse_average_s =
      se.get_double("coarse_average_s", s.coarse_average_s, {0.0, 1e4, true, false});
  s.refine_step_rad_s =
      se.get_double("refine_step_rad_s", s.refine_step_rad_s, io::Range::positive());
  s.refine_half_width_rad_s =
      se.get_double("refine_half_width_rad_s", s.refine_half_width_rad_s, io::Range::positive());
  s.refine_average_s =
      se.get_double("refine_average_s", s.refine_average_s, {0.0, 1e4, true, false});
  s.target_err_rad_s = se.get_double("target_err_rad_s", s.target_err_rad_s, io::Range::positive());
  s.max_rounds = static_cast<std::size_t>(se.get_int("max_rounds", 3, 0, 20));

  const auto op = root.section("optimum");
  c.optimum.half_window = static_cast<std::size_t>(op.get_int("half_window", 3, 1, 50));

  const auto z = root.section("dropping_zone");
  c.zone.mode = z.get_string("mode", c.zone.mode, {"fixed", "follow_charge"});
  c.zone.clearance_diameters =
      z.get_double("clearance_diameters", c.zone.clearance_diameters, {0.0, 100.0});
  c.zone.min_height_r = z.get_double("min_height_r", c.zone.min_height_r, {0.0, 2.0, true, false});

  const auto sl = root.section("slice");
  if (sl.has("enabled")) c.base_mill.slice = sl.get_bool("enabled", c.base_mill.slice);
  if (sl.has("length_m")) {
    c.base_mill.slice_length_m =
        sl.get_double("length_m", c.base_mill.slice_length_m, io::Range::positive());
  }
  if (sl.has("periodic")) c.base_mill.periodic = sl.get_bool("periodic", c.base_mill.periodic);
  if (c.base_mill.slice && !(c.base_mill.slice_length_m < c.base_mill.drum.length_m)) {
    throw InputError(sl.where("length_m") + " = " + io::format_double(c.base_mill.slice_length_m) +
                     " m must be shorter than the drum (" +
                     io::format_double(c.base_mill.drum.length_m) + " m)");
  }
  cfg.reject_unknown_keys();

  c.config_hash = io::content_hash(c.text + "\n# base config\n" + c.base_text + physics +
                                   "\n# strategy " + c.strategy);
  return c;
}

std::uint64_t case_seed(std::uint64_t sweep_seed, double size_mm, std::size_t number) {
  const std::string key =
      std::to_string(sweep_seed) + "|" + io::format_double(size_mm) + "|" + std::to_string(number);
  // Positive and below 2^62: the mill's seed key is a TOML integer.
  return io::fnv1a64(key) >> 2;
}

std::vector<Case> plan_cases(const SweepConfig& config) {
  std::vector<Case> cases;
  for (double size : config.sizes_mm) {
    for (std::size_t n : config.numbers) {
      Case c;
      c.index = cases.size();
      c.size_mm = size;
      c.number = n;
      c.seed = case_seed(config.seed, size, n);
      cases.push_back(c);
    }
  }
  return cases;
}

dem::MillSpec case_mill(const SweepConfig& config, const Case& c, double omega_rad_s) {
  dem::MillSpec m = config.base_mill;
  m.charge.ore_count = c.number;
  m.charge.ore_diameter_m = 1e-3 * c.size_mm;
  m.charge.seed = c.seed;
  m.speed = dem::OmegaSchedule::constant(omega_rad_s);
  m.driven = false;
  return m;
}

dem::ProbeSettings case_probes(const SweepConfig& config, const Case& c) {
  dem::ProbeSettings p = config.base_probes;
  if (config.zone.mode == "fixed") return p;
  const auto& d = config.base_mill.drum;
  const double R = 0.5 * d.diameter_m;
  const double size_m = 1e-3 * c.size_mm;
  // Bulk fill of the whole drum (a slice has the same fill): solid / 0.6 / (π R² L).
  const double solid = static_cast<double>(c.number) * M_PI / 6.0 * size_m * size_m * size_m +
                       static_cast<double>(config.base_mill.charge.ball_count) * M_PI / 6.0 *
                           std::pow(config.base_mill.charge.ball_diameter_m, 3);
  const double bulk = solid / 0.6 / (M_PI * R * R * d.length_m);
  const double depth = bed_depth_m(R, bulk);
  const double floor_r = (-R + depth + config.zone.clearance_diameters * size_m) / R;
  p.zone.y_min = std::max(p.zone.y_min, floor_r);
  p.zone.y_max = std::max(p.zone.y_max, p.zone.y_min + config.zone.min_height_r);
  p.zone.validate("dropping zone of case " + c.key());
  return p;
}

}  // namespace sagmill::sweep
