// sagmill_config_reference: writes docs/config-reference.md from the validators' own schema.
//
// Every config is read through io::ConfigSection getters that state type, default and
// range. With schema recording on, this program runs the real readers over the shipped
// configs, an empty config (so that keys absent from every shipped file still appear with
// their defaults) and a few one-line configs that only select a mode (so that keys read in
// one branch only appear too), and prints what the getters were asked. Nothing about a key's
// type, default or range is written here; only the one-line descriptions below are, and a
// description of a key no reader asks for is an error, so they cannot go stale silently.
//
//   sagmill_config_reference --source-dir DIR [--out FILE] [--verbose]
// The CMake target config-reference regenerates docs/config-reference.md; the ctest test
// ConfigReference.UpToDate fails when the committed file differs.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sagmill/analytic/theory_config.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/drum/drum_mesh.hpp"
#include "sagmill/dem/drum/mill.hpp"
#include "sagmill/dem/measure/mill_run.hpp"
#include "sagmill/dem/measure/output_settings.hpp"
#include "sagmill/dem/measure/probes.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace {

namespace fs = std::filesystem;
namespace io = sagmill::io;
namespace dem = sagmill::dem;
using io::SchemaEntry;

bool g_verbose = false;  // --verbose: why each inline config stopped (which keys it missed)

// One read of a config: a shipped file (which must read cleanly) or an inline text (the
// empty config, a mode selector with the mode's required values), which may stop at the first
// missing required key; what the getters asked before that is recorded all the same.
struct Input {
  std::string file;  ///< relative to data/; empty for an inline text
  std::string text;  ///< inline text
};

// The readers of one config kind. `section_reader` takes the parsed root (and the
// directory that relative paths are resolved against); `path_reader` reads a file itself.
struct Kind {
  std::string title;
  std::string intro;
  std::vector<Input> inputs;
  std::function<void(const io::Config&, const fs::path&)> section_reader;
  std::function<void(const fs::path&)> path_reader;
};

// Unit from the key's suffix (the naming convention of every config key); longest first.
std::string unit_of(const std::string& key, io::ValueType type) {
  if (type == io::ValueType::table || type == io::ValueType::table_array) return "";
  static const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"_j_per_kg", "J/kg"}, {"_n_m_s", "N·m·s"},
      {"_kg_m3", "kg/m³"},   {"_kg_m2", "kg·m²"},
      {"_rad_s", "rad/s"},   {"_per_kg", "1/kg"},
      {"_per_s", "1/s"},     {"_m_s2", "m/s²"},
      {"_m_s", "m/s"},       {"_n_m", "N·m"},
      {"_deg", "°"},         {"_mm", "mm"},
      {"_pa", "Pa"},         {"_ohm", "Ω"},
      {"_wb", "Wb"},         {"_m", "m"},
      {"_s", "s"},           {"_j", "J"},
      {"_h", "H"},           {"_a", "A"},
      {"_v", "V"},           {"_r", "R (drum radius)"}};
  const auto suffix_unit = [](const std::string& name) -> std::string {
    for (const auto& [suffix, unit] : suffixes) {
      if (name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        return unit;
      }
    }
    return "";
  };
  const std::size_t dot = key.find_last_of('.');
  const std::string last = key.substr(dot == std::string::npos ? 0 : dot + 1);
  std::string unit = suffix_unit(last);
  // The numbers of a table named with a unit ([sweep.sizes_mm] from/to/step/values).
  if (unit.empty() && dot != std::string::npos &&
      (type == io::ValueType::number || type == io::ValueType::number_array)) {
    const std::string parent = key.substr(0, dot);
    const std::size_t pdot = parent.find_last_of('.');
    unit = suffix_unit(parent.substr(pdot == std::string::npos ? 0 : pdot + 1));
  }
  return unit;
}

// One-line meanings, by "kind title|key". The schema itself is never written here.
const std::map<std::string, std::string>& descriptions() {
  static const std::map<std::string, std::string> d = {
      {"sag_dem|materials_file",
       "materials file (relative to this config); absent: [[material]] "
       "tables here, else data/materials/paper-table1.toml"},
      {"sag_dem|drum.wall", "shell as a triangle mesh (lifters) or an analytic cylinder"},
      {"sag_dem|drum.liner_material", "material name of the shell and lifters"},
      {"sag_dem|drum.mesh.file",
       "import the drum from a mesh file (.stl, .obj or .ply) instead of generating it"},
      {"sag_dem|drum.mesh.max_triangles",
       "checked before the file is read (its header or a pass over it; docs/security.md)"},
      {"sag_dem|slice.enabled", "simulate an axial slice of the drum, scaled to the full drum"},
      {"sag_dem|slice.periodic", "periodic end planes instead of end walls (needs a slice)"},
      {"sag_dem|charge.fill", "fill by a packed lattice or a particle factory"},
      {"sag_dem|charge.seed", "random seed of the fill"},
      {"sag_dem|speed.mode", "constant speed, a ramp, a piecewise-linear schedule, or driven"},
      {"sag_dem|simulation.time_step_s", "0: a fraction (rayleigh_fraction) of the Rayleigh time"},
      {"sag_dem|run.max_time_s", "simulated time limit of the run"},
      {"sag_dem|run.average_s", "averaging time once the steady state is reached"},
      {"sag_dem|steady_state.windows", "consecutive windows whose means must agree"},
      {"sag_dem|probes.profile_smooth_deg", "-1: the lifter spacing"},
      {"sag_dem|output.vtk_interval_s", "0: only the final frame"},
      {"sag_dem|output.checkpoint_interval_s", "0: only on SIGINT/SIGTERM"},
      {"sweep|dem.config", "the base sag_dem config (relative to this file)"},
      {"sweep|sweep.strategy", "independent runs per speed, a warm-started ladder, or a search"},
      {"sweep|sweep.seed", "seed hashed with each case's size and number"},
      {"sag_control scenario|scenario.name", "default: the file's name without extension"},
      {"sag_control scenario|scenario.initial_speed_rad_s", "not with start_at_target"},
      {"sag_control scenario|target.paper_target_rad_s",
       "the paper's value, for comparison; absent: none"},
      {"sag_control scenario|target.paper_v_op_rad_s",
       "the paper's value, for comparison; absent: none"},
      {"sag_control scenario|target.gear_ratio", "motor speed / mill speed"},
      {"sag_control scenario|run[].controller", "one run per [[run]] table"},
      {"sag_control scenario|controller.pi.kp", "default: designed from bandwidth_rad_s"},
      {"sag_control scenario|controller.pi.ki", "default: designed from bandwidth_rad_s"},
      {"sag_control scenario|load.file",
       "CSV of the table load (type = \"table\"), or a sweep's nz_curves.csv (type = \"dem\")"},
      {"sag_control scenario|load.sweep",
       "dem: the sweep config the table must come from (its config hash is checked)"},
      {"sag_control scenario|load.interpolation", "dem: of the torque between the speeds"},
      {"sag_control scenario|load.sigma", "dem: T = mean + sigma × standard error"},
      {"sag_control scenario|load.min_points", "dem: usable points the case needs"},
      {"sag_control scenario|load.step_scale",
       "dem: the mill torque × this from step_time_s on (a change of charge)"},
      {"sag_control scenario|target.optimal_speeds",
       "V_op of the case from a sweep's optimal_speeds.csv (not with speed_rad_s)"},
      {"sag_control scenario|target.gear_efficiency",
       "T_motor = T_mill / (n eta) while driving, T_mill eta / n overhauling"},
      {"sag_control scenario|motor.rotor_inertia_kg_m2",
       "with [mill] or [motor.sizing]; default: the rule's estimate, else 0.01"},
      {"sag_control scenario|motor.sizing", "size the motor for the load (docs/control.md)"},
      {"sag_control scenario|motor.sizing.torque_margin", "T_r / T_load at the target"},
      {"sag_control scenario|motor.sizing.overload", "I_max / I_r = T_max / T_r"},
      {"sag_control scenario|motor.sizing.speed_margin", "top speed / target speed"},
      {"sag_control scenario|motor.sizing.rated_frequency_hz",
       "pole pairs: the electrical frequency at the target nearest this"},
      {"sag_control scenario|motor.sizing.reactance_pu", "w_e,max L I_max / V"},
      {"sag_control scenario|motor.sizing.resistance_pu", "R I_max / V"},
      {"sag_control scenario|motor.sizing.voltage_headroom",
       "|v| at the top speed and I_max = (1 − h) V"},
      {"sag_control scenario|motor.sizing.shear_stress_pa", "air-gap shear stress at T_r (rotor)"},
      {"sag_control scenario|mill", "the mill's inertia, computed (docs/control.md)"},
      {"sag_control scenario|mill.sweep",
       "the sweep whose drum and case fill it is; default: load.sweep"},
      {"sag_control scenario|mill.charge",
       "fill: the charge from the sweep's DEM fill; none: leave it out"},
      {"sag_control scenario|mill.end_wall_opening_radius_m", "the trunnion opening (0: discs)"},
      {"sag_control scenario|mill.lifter_density_kg_m3", "default: liner_density_kg_m3"},
      {"sag_control scenario|run[].c", "this run's gain; default: [controller.smc]"},
      {"sag_control scenario|run[].k", "this run's gain; default: [controller.smc]"},
      {"sag_control scenario|run[].epsilon", "this run's gain; default: [controller.smc]"},
      {"sag_control scenario|run[].boundary_layer", "this run's; default: [controller.smc]"},
      {"sag_control scenario|run[].kp", "this run's gain; default: [controller.pi]"},
      {"sag_control scenario|run[].ki", "this run's gain; default: [controller.pi]"},
      {"sag_control scenario|load.x_column",
       "default: t_s against time, speed_rad_s against speed"},
      {"sweep|slice.enabled", "absent: the base config's [slice]"},
      {"sweep|slice.length_m", "absent: the base config's [slice]"},
      {"sweep|slice.periodic", "absent: the base config's [slice]"},
      {"sweep|sweep.sizes_mm.values", "the list; or from, to, step"},
      {"sweep|sweep.numbers.values", "the list; or from, to, step"},
      {"sweep|sweep.speeds_rad_s.values", "the list; or from, to, step"},
      {"sweep|sweep.sizes_mm.from", "required without values"},
      {"sweep|sweep.numbers.from", "required without values"},
      {"sweep|sweep.speeds_rad_s.from", "required without values"},
      {"sweep|dropping_zone.mode",
       "fixed: [probes.dropping_zone] as given; follow_charge: raised above the bed"},
      {"sweep|optimum.half_window", "points each side of the maximum in the local fit"},
      {"sag_dem|speed.omega_rad_s", "drum speed; required with mode = \"ramp\""},
      {"sag_dem|speed.ramp_end_s", "end of the ramp (mode = \"ramp\")"},
      {"sag_dem|charge.ore_count", "number of ore particles"},
      {"sag_dem|charge.ball_count", "number of steel balls"},
      {"sag_dem|charge.ore_size_mm", "ore particle diameter; the smallest of a distribution"},
      {"sag_dem|charge.ore_size_max_mm",
       "a size distribution from ore_size_mm to this (leave out: one size)"},
      {"sag_dem|charge.ore_size_exponent",
       "Schuhmann modulus m: mass finer than d grows as d^m (1: equal mass per mm)"},
      {"sag_dem|charge.ball_size_mm", "ball diameter"},
      {"sag_dem|drum.diameter_m", "inner shell diameter (liner surface between the lifters)"},
      {"sag_dem|drum.length_m", "inner length between the end walls"},
      {"sag_dem|drum.lifters.height_m", "radial height at the lifter centre line"},
      {"sag_dem|drum.lifters.face_angle_deg", "side faces from the lifter centre line"},
      {"sag_dem|slice.length_m", "axial length of the slice"},
      {"sag_dem|steady_state.relative_tolerance", "allowed relative spread of the window means"},
      {"sag_theory|speed.step_rad_s", "step of the speed table"},
      {"sag_theory|ball.density_kg_m3", "only the impact energy depends on the ball"},
      {"sag_control scenario|target.model", "response-surface model giving the target speed"},
      {"sag_control scenario|load.live",
       "dem: co-simulate the sweep's own DEM charge of the case (docs/control.md section 7)"},
      {"sag_control scenario|load.live.warmup_s", "the charge turned at the initial speed first"},
      {"sag_control scenario|load.live.warmup_average_s",
       "the initial torque: the mean over the warm-up's last seconds (0: the last step)"},
      {"sag_control scenario|load.live.drum_speed",
       "linear: between the drive's speeds at the interval's ends; held: at its start"},
      {"sag_control scenario|load.live.table", "also run the scenario on the table, beside it"},
      {"sag_control scenario|load.live.checkpoint_interval_s",
       "simulated s between checkpoints with --out (0: on a signal only)"},
      {"sag_control scenario|load.type",
       "load torque: constant, a step, a ramp, a CSV table, or the DEM's torque curve"},
  };
  return d;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v)
    out += (out.empty() ? "" : sep) + s;
  return out;
}

// Markdown table cell: a '|' would end the cell.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out.empty() ? "—" : out;
}

std::string code(const std::string& s) {
  return s.empty() ? std::string() : "`" + s + "`";
}

std::vector<SchemaEntry> record_kind(const Kind& kind, const fs::path& data_dir,
                                     const fs::path& tmp_dir) {
  std::vector<SchemaEntry> schema;
  int inline_index = 0;
  for (const Input& in : kind.inputs) {
    const bool shipped = !in.file.empty();
    // An inline config is FILE.toml (in a folder of its own), since a reader may default to
    // the file's name (a scenario's name) and the reference shows that default.
    const fs::path path =
        shipped ? data_dir / in.file : tmp_dir / std::to_string(inline_index++) / "FILE.toml";
    if (!shipped) {
      fs::create_directories(path.parent_path());
      // "@DATA@": the shipped data folder (an inline sweep names a shipped base config).
      std::string text = in.text;
      for (std::size_t at; (at = text.find("@DATA@")) != std::string::npos;)
        text.replace(at, 6, data_dir.string());
      io::write_file_atomically(path, text);
    }
    try {
      if (kind.section_reader) {
        const io::Config cfg = io::Config::load_file(path);
        cfg.record_schema();
        try {
          kind.section_reader(cfg, path.parent_path());
        } catch (const std::exception&) {
          merge_schema(schema, cfg.schema());
          throw;
        }
        merge_schema(schema, cfg.schema());
      } else {
        io::SchemaCapture capture;
        try {
          kind.path_reader(path);
        } catch (const std::exception&) {
          merge_schema(schema, capture.schema_of(path.string()));
          throw;
        }
        merge_schema(schema, capture.schema_of(path.string()));
      }
    } catch (const std::exception& e) {
      // A shipped config that does not read is a broken release, not a gap in the schema.
      if (shipped) throw;
      if (g_verbose) std::cerr << kind.title << ": inline config stopped: " << e.what() << "\n";
    }
  }
  return schema;
}

void write_kind(std::ostream& out, const Kind& kind, const std::vector<SchemaEntry>& schema) {
  out << "## " << kind.title << "\n\n" << kind.intro << "\n\n";
  out << "| Key | Type | Unit | Default | Allowed | Required | Meaning |\n";
  out << "|---|---|---|---|---|---|---|\n";
  const auto& desc = descriptions();
  for (const SchemaEntry& e : schema) {
    std::string def = code(e.defaults.empty() ? "" : e.defaults.front());
    // A fallback computed from other keys (a mode, another value): the first is the one
    // an empty config gets; the others are named so the reader knows it varies.
    if (e.defaults.size() > 1) {
      std::vector<std::string> rest(e.defaults.begin() + 1, e.defaults.end());
      for (auto& r : rest)
        r = code(r);
      def += rest.size() <= 3 ? " (depends on other keys; also " + join(rest, ", ") + ")"
                              : " (depends on other keys or the file)";
    }
    const std::string required = e.required ? (e.optional ? "in some modes" : "yes") : "no";
    const auto it = desc.find(kind.title + "|" + e.key);
    out << "| `" << e.key << "` | " << io::value_type_name(e.type) << " | "
        << cell(unit_of(e.key, e.type)) << " | " << cell(def) << " | "
        << cell(join(e.allowed, "; ")) << " | " << required << " | "
        << cell(it == desc.end() ? "" : it->second) << " |\n";
  }
  out << "\n";
}

std::vector<Kind> kinds() {
  const auto sag_dem_reader = [](const io::Config& cfg, const fs::path& base) {
    const auto root = cfg.root();
    (void)dem::read_mill_spec(root, base);
    (void)dem::ProbeSettings::from_config(root.section("probes"));
    (void)dem::RunProtocol::from_config(root);
    (void)dem::read_output_settings(root);
    cfg.reject_unknown_keys();
  };
  // sag_dem reads a materials file's [[material]] tables inline too: reading the shipped
  // materials file as a sag_dem config records them without typing a table here.
  std::vector<Kind> k;
  k.push_back({"sag_dem",
               "`sag_dem run CONFIG.toml` (default `data/sag_dem.toml`; also the `[dem] config` "
               "of a sweep). Readers: `dem::read_mill_spec`, `dem::ProbeSettings::from_config`, "
               "`dem::RunProtocol::from_config`, `dem::read_output_settings`.",
               {{"", ""},
                {"sag_dem.toml", ""},
                {"sag_dem/default-slice.toml", ""},
                {"sag_dem/small-drum.toml", ""},
                {"sweeps/dem-slice.toml", ""},
                {"materials/paper-table1.toml", ""},
                {"", "[speed]\nmode = \"ramp\"\nomega_rad_s = 1.0\nramp_end_s = 1.0\n"},
                {"", "[speed]\nmode = \"schedule\"\n"},
                {"", "[speed]\nmode = \"driven\"\n"},
                {"", "[drum.mesh]\nfile = \"absent.stl\"\n"}},
               sag_dem_reader,
               {}});
  k.push_back({"materials",
               "A materials file (`data/materials/paper-table1.toml`, the `materials_file` of a "
               "sag_dem config). Reader: `dem::read_materials`.",
               {{"", ""}, {"materials/paper-table1.toml", ""}},
               [](const io::Config& cfg, const fs::path&) {
                 (void)dem::read_materials(cfg.root());
                 cfg.reject_unknown_keys();
               },
               {}});
  k.push_back({"drum",
               "A drum file (`data/drum/paper-drum.toml`); the same keys are the `[drum]` of a "
               "sag_dem config. Reader: `dem::DrumParameters::from_config`.",
               {{"", ""}, {"drum/paper-drum.toml", ""}},
               [](const io::Config& cfg, const fs::path&) {
                 (void)dem::DrumParameters::from_config(cfg.root().section("drum"));
                 cfg.reject_unknown_keys();
               },
               {}});
  k.push_back({"sweep",
               "`sag_sweep run SWEEP.toml` (`data/sweeps/`). Reader: `sweep::read_sweep_config`; "
               "its base config is a sag_dem config (above).",
               {{"", ""},
                {"sweeps/quick.toml", ""},
                {"sweeps/paper.toml", ""},
                {"sweeps/compare-strategies.toml", ""},
                {"",
                 "[dem]\nconfig = \"@DATA@/sweeps/dem-slice.toml\"\n[sweep.sizes_mm]\n"
                 "values = [75.0]\n[sweep.numbers]\nvalues = [100]\n"
                 "[sweep.speeds_rad_s]\nvalues = [1.3, 1.4, 1.5]\n"}},
               {},
               [](const fs::path& p) { (void)sagmill::sweep::read_sweep_config(p); }});
  k.push_back(
      {"sag_control scenario",
       "`sag_control run SCENARIO.toml` (`data/scenarios/`). Reader: "
       "`control::load_scenario`.",
       {{"", ""},
        {"scenarios/paper-low-speed.toml", ""},
        {"scenarios/paper-high-speed.toml", ""},
        {"scenarios/paper-start.toml", ""},
        {"scenarios/paper-comparison.toml", ""},
        {"scenarios/paper-disturbance.toml", ""},
        {"scenarios/mill-drive.toml", ""},
        {"scenarios/mill-dem-comparison.toml", ""},
        {"scenarios/mill-dem-disturbance.toml", ""},
        {"scenarios/mill-dem-step-tuned.toml", ""},
        {"scenarios/cosim-disturbance.toml", ""},
        {"", "[load]\ntype = \"step\"\nstep_torque_n_m = 1.0\n"},
        {"", "[load]\ntype = \"ramp\"\nramp_to_n_m = 1.0\nramp_end_s = 1.0\n"},
        {"", "[load]\ntype = \"table\"\n"},
        {"", "[load]\ntype = \"table\"\nagainst = \"speed\"\n"},
        {"", "[motor]\nspeed_frame = \"mechanical\"\nrotor_inertia_kg_m2 = 1.0\n[motor.sizing]\n"},
        {"", "[[run]]\ncontroller = \"boundary_layer\"\nboundary_layer = 2.0\n"}},
       {},
       [](const fs::path& p) { (void)sagmill::control::load_scenario(p); }});
  k.push_back({"sag_theory",
               "`sag_theory --config FILE` (default `data/theory.toml`). Reader: "
               "`analytic::read_theory_config`.",
               {{"", ""}, {"theory.toml", ""}},
               [](const io::Config& cfg, const fs::path&) {
                 (void)sagmill::analytic::read_theory_config(cfg.root());
                 cfg.reject_unknown_keys();
               },
               {}});
  return k;
}

std::string generate(const fs::path& source_dir) {
  const fs::path data_dir = fs::absolute(source_dir) / "data";
  const fs::path tmp_dir =
      fs::temp_directory_path() / ("sagmill-config-reference-" + std::to_string(::getpid()));
  fs::create_directories(tmp_dir);
  std::ostringstream out;
  out << "# Configuration reference\n\n"
      << "<!-- Generated by tools/config_reference.cpp from the validators' own schema; do "
         "not edit. Regenerate with `cmake --build BUILD --target config-reference`. -->\n\n"
      << "Every key of every config kind, as its reader asks for it: type, default when "
         "absent, allowed values and whether it is required. The unit follows from the key's "
         "suffix (`_m`, `_mm`, `_s`, `_rad_s`, `_deg`, …; `_r` is a fraction of the drum "
         "radius). `name[]` is each table of an array of tables (`[[name]]`). A key no reader "
         "asks for is an error (with a did-you-mean hint), never a silent default. "
         "\"Required: in some modes\" means another key (a mode) decides.\n\n";
  std::map<std::string, bool> used;
  for (const auto& [key, text] : descriptions())
    used[key] = false;
  std::vector<Kind> all = kinds();
  for (const Kind& kind : all) {
    const std::vector<SchemaEntry> schema = record_kind(kind, data_dir, tmp_dir);
    for (const auto& e : schema) {
      const auto it = used.find(kind.title + "|" + e.key);
      if (it != used.end()) it->second = true;
    }
    write_kind(out, kind, schema);
  }
  fs::remove_all(tmp_dir);
  for (const auto& [key, ok] : used) {
    if (!ok) throw sagmill::InputError("description of '" + key + "': no reader asks for it");
  }
  std::string text = out.str();
  while (text.size() > 1 && text.compare(text.size() - 2, 2, "\n\n") == 0)
    text.pop_back();  // one newline at the end of the file
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path source_dir, out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--source-dir" && i + 1 < argc) {
      source_dir = argv[++i];
    } else if (a == "--verbose") {
      g_verbose = true;
    } else if (a == "--out" && i + 1 < argc) {
      out_path = argv[++i];
    } else {
      std::cerr << "usage: sagmill_config_reference --source-dir DIR [--out FILE] [--verbose]\n";
      return 2;
    }
  }
  if (source_dir.empty()) {
    std::cerr << "usage: sagmill_config_reference --source-dir DIR [--out FILE] [--verbose]\n";
    return 2;
  }
  try {
    const std::string text = generate(source_dir);
    if (out_path.empty()) {
      std::cout << text;
    } else {
      io::write_file_atomically(out_path, text);
    }
  } catch (const std::exception& e) {
    std::cerr << "sagmill_config_reference: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
