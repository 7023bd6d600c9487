#include "sagmill/control/scenario.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/rsm/response_model.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace sagmill::control {

namespace fs = std::filesystem;
using io::Range;

double target_from_model(const fs::path& model_path, double size_mm, double number,
                         double gear_ratio, bool* inside_region) {
  const auto model = rsm::load_model(model_path);
  const std::map<std::string, double> x = {{"size_mm", size_mm}, {"number", number}};
  if (inside_region) *inside_region = model.inside_design_region(x);
  return gear_ratio * model.predict(x);  // Eq. (20): w0 = n V_op
}

namespace {

// A file named in the scenario: absolute, next to the scenario, or shipped data.
fs::path resolve(const std::string& name, const fs::path& scenario) {
  const fs::path p(name);
  if (p.is_absolute()) return p;
  const fs::path beside = scenario.parent_path() / p;
  if (fs::exists(beside)) return beside;
  if (fs::exists(p)) return p;
  return io::find_data_file(name);
}

std::optional<double> optional_double(const io::ConfigSection& s, const char* key, Range r) {
  if (!s.has(key)) return std::nullopt;
  return s.get_double(key, 0.0, r);
}

// The electrical parameters of a sized motor come from the rule ([motor.sizing]); giving
// them too would leave two answers.
constexpr const char* kSizedKeys[] = {"pole_pairs",     "flux_wb",         "inductance_h",
                                      "resistance_ohm", "current_limit_a", "max_speed_rad_s",
                                      "inertia_kg_m2"};

MotorParams read_motor(const io::ConfigSection& s, bool sized, bool mill_inertia) {
  MotorParams m;
  if (sized) {
    for (const char* key : kSizedKeys) {
      if (s.has(key)) {
        throw InputError(s.where(key) + ": set by [motor.sizing] (" +
                         (std::string(key) == "inertia_kg_m2"
                              ? std::string("the rotor's from the rule, or rotor_inertia_kg_m2")
                              : std::string("the rule of docs/control.md")) +
                         "); remove it, or remove [motor.sizing] to give the motor by hand");
      }
    }
  } else {
    m.pole_pairs = static_cast<int>(s.get_int("pole_pairs", 4, 1, 1000));
    m.flux_wb = s.get_double("flux_wb", 0.2, Range::positive());
    m.inductance_h = s.get_double("inductance_h", 1e-3, Range::positive());
    m.resistance_ohm = s.get_double("resistance_ohm", 0.5, Range::positive());
    if (mill_inertia && s.has("inertia_kg_m2")) {
      throw InputError(s.where("inertia_kg_m2") +
                       ": the inertia at the motor shaft is computed from [mill] (rotor + mill / "
                       "n²); give the rotor's as motor.rotor_inertia_kg_m2");
    }
    m.inertia_kg_m2 = s.get_double("inertia_kg_m2", 0.01, Range::positive());
    m.current_limit_a = s.get_double("current_limit_a", 20.0, Range::positive());
    m.max_speed_rad_s = s.get_double("max_speed_rad_s", 0.0, Range::non_negative());
  }
  m.viscous_friction_n_m_s = s.get_double("viscous_friction_n_m_s", 0.0, Range::non_negative());
  m.voltage_limit_v = s.get_double("voltage_limit_v", 100.0, Range::positive());
  m.frame = s.get_string("speed_frame", "electrical", {"electrical", "mechanical"}) == "mechanical"
                ? SpeedFrame::kMechanical
                : SpeedFrame::kElectrical;
  if (sized && m.frame != SpeedFrame::kMechanical) {
    throw InputError(s.where("speed_frame") +
                     ": a motor sized for the load ([motor.sizing]) is controlled in the "
                     "mechanical frame; set speed_frame = \"mechanical\"");
  }
  return m;
}

SizingRule read_sizing(const io::ConfigSection& s) {
  SizingRule r;
  r.torque_margin = s.get_double("torque_margin", r.torque_margin, Range{1.0, 100.0});
  r.overload = s.get_double("overload", r.overload, Range{1.0, 100.0});
  r.speed_margin = s.get_double("speed_margin", r.speed_margin, Range{1.0, 100.0});
  r.rated_frequency_hz =
      s.get_double("rated_frequency_hz", r.rated_frequency_hz, Range{0.0, 1e5, true, false});
  r.reactance_pu = s.get_double("reactance_pu", r.reactance_pu, Range{0.0, 1.0, true, true});
  r.resistance_pu = s.get_double("resistance_pu", r.resistance_pu, Range{0.0, 1.0, true, true});
  r.voltage_headroom =
      s.get_double("voltage_headroom", r.voltage_headroom, Range{0.0, 1.0, false, true});
  r.shear_stress_pa = s.get_double("shear_stress_pa", r.shear_stress_pa, Range::positive());
  r.rotor_length_to_diameter =
      s.get_double("rotor_length_to_diameter", r.rotor_length_to_diameter, Range::positive());
  r.rotor_density_kg_m3 =
      s.get_double("rotor_density_kg_m3", r.rotor_density_kg_m3, Range::positive());
  r.validate(s.path());
  return r;
}

MillConstruction read_construction(const io::ConfigSection& s) {
  MillConstruction c;
  c.shell_thickness_m = s.get_double("shell_thickness_m", c.shell_thickness_m, Range::positive());
  c.shell_density_kg_m3 =
      s.get_double("shell_density_kg_m3", c.shell_density_kg_m3, Range::positive());
  c.liner_thickness_m = s.get_double("liner_thickness_m", c.liner_thickness_m, Range::positive());
  c.liner_density_kg_m3 =
      s.get_double("liner_density_kg_m3", c.liner_density_kg_m3, Range::positive());
  c.lifter_density_kg_m3 =
      s.get_double("lifter_density_kg_m3", c.liner_density_kg_m3, Range::positive());
  c.end_wall_thickness_m =
      s.get_double("end_wall_thickness_m", c.end_wall_thickness_m, Range::positive());
  c.end_wall_density_kg_m3 =
      s.get_double("end_wall_density_kg_m3", c.end_wall_density_kg_m3, Range::positive());
  c.end_wall_opening_radius_m =
      s.get_double("end_wall_opening_radius_m", c.end_wall_opening_radius_m, Range::non_negative());
  return c;
}

struct LoadRead {
  LoadTorque load = LoadTorque::constant(0.0);
  std::optional<DemTorqueCurve> dem;
  fs::path sweep;
};

LoadRead read_load(const io::ConfigSection& s, const fs::path& scenario, const Gear& gear,
                   double size_mm, double number) {
  const std::string type =
      s.get_string("type", "constant", {"constant", "step", "ramp", "table", "dem"});
  LoadRead out;
  if (type == "dem") {
    // The mill's torque against its speed from a sweep's nz_curves.csv, the case of
    // [target] size_mm and number, through the gear.
    if (!s.has("file"))
      throw InputError(s.where("file") + ": a DEM load needs a sweep's nz_curves.csv");
    DemCurveOptions o;
    o.interpolation = s.get_string("interpolation", "pchip", {"pchip", "linear"}) == "linear"
                          ? CurveInterpolation::kLinear
                          : CurveInterpolation::kPchip;
    o.min_points = static_cast<std::size_t>(s.get_int("min_points", 3, 2, 100000));
    const double k_sigma = s.get_double("sigma", 0.0, Range{-10.0, 10.0});
    // A sudden change of charge: the mill's torque × step_scale from step_time_s on.
    const double step_scale = s.get_double("step_scale", 1.0, Range{0.0, 10.0});
    const double step_time = s.has("step_time_s")
                                 ? s.get_double("step_time_s", 1.0, Range::non_negative())
                                 : (step_scale != 1.0 ? 1.0 : -1.0);
    const fs::path file = resolve(s.get_string("file", ""), scenario);
    try {
      out.dem = read_dem_torque_curve(file, size_mm, number, o);
    } catch (const InputError& e) {
      throw InputError(s.where("file") + ": " + e.what());
    }
    if (s.has("sweep")) {
      // The table must come from this sweep config: same hash as its provenance line.
      out.sweep = resolve(s.get_string("sweep", ""), scenario);
      const auto cfg = sweep::read_sweep_config(out.sweep);
      if (cfg.config_hash != out.dem->provenance.config_hash) {
        throw InputError(s.where("sweep") + ": " + file.string() +
                         " was written by a sweep of "
                         "config_hash " +
                         out.dem->provenance.config_hash + ", but " + out.sweep.string() +
                         " hashes to " + cfg.config_hash +
                         " (an edited config, base config or materials file): run the sweep "
                         "again, or name the config it came from");
      }
    }
    out.load = LoadTorque::mill_curve(out.dem->curve, gear, k_sigma, step_scale, step_time);
    return out;
  }
  const double torque = s.get_double("torque_n_m", 0.0);
  if (type == "constant") {
    out.load = LoadTorque::constant(torque);
    return out;
  }
  if (type == "step") {
    out.load = LoadTorque::step(torque, s.require_double("step_torque_n_m"),
                                s.get_double("step_time_s", 1.0, Range::non_negative()));
    return out;
  }
  if (type == "ramp") {
    out.load = LoadTorque::ramp(torque, s.require_double("ramp_to_n_m"),
                                s.get_double("ramp_start_s", 0.0, Range::non_negative()),
                                s.require_double("ramp_end_s", Range::positive()));
    return out;
  }
  const std::string against = s.get_string("against", "time", {"time", "speed"});
  const std::string at = s.get_string("at", "motor", {"motor", "mill"});
  const std::string x_col = s.get_string("x_column", against == "time" ? "t_s" : "speed_rad_s");
  const std::string y_col = s.get_string("torque_column", "torque_n_m");
  if (!s.has("file")) throw InputError(s.where("file") + ": a table load needs a CSV file");
  const fs::path file = resolve(s.get_string("file", ""), scenario);
  const auto table = io::read_csv(file);
  const std::size_t xi = table.column(x_col), yi = table.column(y_col);
  std::vector<double> x, y;
  // At the mill side: w_m = n w_mill and T_motor through the gear (against time: the
  // mill turning forward).
  const bool mill = at == "mill";
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double xv = table.number(r, xi), yv = table.number(r, yi);
    const bool speed = against == "speed";
    x.push_back(mill && speed ? gear.motor_speed(xv) : xv);
    y.push_back(mill ? gear.motor_torque(yv, speed ? xv : 1.0) : yv);
  }
  out.load = LoadTorque::table(against == "time" ? LoadKind::kTableTime : LoadKind::kTableSpeed,
                               std::move(x), std::move(y), file.string());
  return out;
}

std::string effective_overrides(const ScenarioOverrides& o) {
  std::ostringstream s;
  s.precision(17);
  if (o.controller) s << "|controller=" << *o.controller;
  if (o.duration_s) s << "|duration_s=" << *o.duration_s;
  if (o.sample_period_s) s << "|sample_period_s=" << *o.sample_period_s;
  if (o.model_path) s << "|model=" << *o.model_path;
  if (o.band_fraction) s << "|band_fraction=" << *o.band_fraction;
  return s.str();
}

}  // namespace

Scenario load_scenario(const fs::path& path, const ScenarioOverrides& overrides) {
  const auto cfg = io::Config::load_file(path);
  const auto root = cfg.root();
  Scenario sc;
  sc.source = path;
  const auto meta = root.section("scenario");
  sc.name = meta.get_string("name", path.stem().string());
  // The name names the output files (<name>_<controller>.csv in --out): never a path.
  if (sc.name.empty() || sc.name.find('/') != std::string::npos || sc.name.front() == '.' ||
      sc.name.find('\0') != std::string::npos) {
    throw InputError(meta.where("name") + ": \"" + sc.name +
                     "\" cannot name output files (<name>_<controller>.csv): it must not be empty, "
                     "hold '/' or start with '.'");
  }
  sc.description = meta.get_string("description", "");
  auto& setup = sc.setup;
  setup.duration_s = meta.get_double("duration_s", 2.0, Range::positive());
  setup.initial_speed = meta.get_double("initial_speed_rad_s", 0.0);
  const bool start_at_target = meta.get_bool("start_at_target", false);
  if (start_at_target && meta.has("initial_speed_rad_s")) {
    throw InputError(meta.where("start_at_target") +
                     ": give either start_at_target or initial_speed_rad_s, not both");
  }

  // Runs: a controller each, optionally with its own gains (the scenario's otherwise).
  for (const auto& run : root.section_array("run")) {
    const ControllerKind kind =
        controller_from_string(run.get_string("controller", "improved", controller_names()));
    RunGains g;
    g.kind = kind;
    for (const char* key : {"c", "k", "epsilon", "boundary_layer"}) {
      if (run.has(key)) {
        if (kind == ControllerKind::kPi)
          throw InputError(run.where(key) + ": a sliding mode gain for the pi controller");
        g.smc_keys.emplace_back(key, run.get_double(key, 1.0, Range::positive()));
      }
    }
    for (const char* key : {"kp", "ki"}) {
      if (run.has(key)) {
        if (kind != ControllerKind::kPi)
          throw InputError(run.where(key) + ": a PI gain for the " + to_string(kind) +
                           " controller");
        g.pi_keys.emplace_back(
            key,
            run.get_double(key, 1.0,
                           std::string(key) == "kp" ? Range::positive() : Range::non_negative()));
      }
    }
    sc.controllers.push_back(kind);
    sc.run_gains.push_back(g);
  }
  if (sc.controllers.empty()) {
    sc.controllers.push_back(ControllerKind::kImproved);
    sc.run_gains.push_back(RunGains{ControllerKind::kImproved, {}, {}});
  }

  // Target, Eq. (20), and the gear.
  const auto tgt = root.section("target");
  auto& target = sc.target;
  target.gear_ratio = tgt.get_double("gear_ratio", 30.0, Range::positive());
  sc.gear.ratio = target.gear_ratio;
  sc.gear.efficiency = tgt.get_double("gear_efficiency", 1.0, Range{0.0, 1.0, true, false});
  target.paper_target_rad_s = optional_double(tgt, "paper_target_rad_s", Range::any());
  target.paper_v_op_rad_s = optional_double(tgt, "paper_v_op_rad_s", Range::any());
  const auto direct = optional_double(tgt, "speed_rad_s", Range::any());
  const bool from_sweep = tgt.has("optimal_speeds");
  if (direct && from_sweep) {
    throw InputError(tgt.where("optimal_speeds") +
                     ": give either speed_rad_s or optimal_speeds, not both");
  }
  const std::string optimal_speeds = from_sweep ? tgt.get_string("optimal_speeds", "") : "";
  const std::string model_name = tgt.get_string("model", "models/paper-eq13.json");
  target.size_mm = tgt.get_double("size_mm", 75.0, Range::positive());
  target.number = tgt.get_double("number", 10000.0, Range::positive());

  const auto motor_section = root.section("motor");
  const bool sized = motor_section.has("sizing");
  const bool has_mill = root.has("mill");
  setup.motor = read_motor(motor_section, sized, has_mill);
  if (sized) sc.sizing_rule = read_sizing(motor_section.section("sizing"));
  std::optional<double> rotor_inertia;
  if (has_mill || sized) {
    rotor_inertia = optional_double(motor_section, "rotor_inertia_kg_m2", Range::positive());
  } else if (motor_section.has("rotor_inertia_kg_m2")) {
    throw InputError(motor_section.where("rotor_inertia_kg_m2") +
                     ": the rotor's inertia is added to a computed mill inertia ([mill]) or "
                     "a sized motor ([motor.sizing]); without them give motor.inertia_kg_m2");
  }
  const auto cl = root.section("current_loop");
  setup.current_loop.mode = cl.get_string("mode", "ideal", {"ideal", "pi"}) == "pi"
                                ? CurrentMode::kPiLoop
                                : CurrentMode::kIdeal;
  setup.current_loop.bandwidth_rad_s = cl.get_double("bandwidth_rad_s", 2000.0, Range::positive());

  const auto ctl = root.section("controller");
  setup.controller.sample_period_s = ctl.get_double("sample_period_s", 1e-4, Range::positive());
  const auto smc = ctl.section("smc");
  setup.controller.smc.c = smc.get_double("c", 10.0, Range::positive());
  setup.controller.smc.k = smc.get_double("k", 5.0, Range::positive());
  setup.controller.smc.epsilon = smc.get_double("epsilon", 0.1, Range::positive());
  setup.controller.smc.boundary_layer = smc.get_double("boundary_layer", 1.0, Range::positive());
  // PI speed loop: explicit gains, or designed from a bandwidth (design_pi) once the
  // inertia, and so M, is known.
  const auto pi = ctl.section("pi");
  const double wn = pi.get_double("bandwidth_rad_s", 40.0, Range::positive());
  // (Read now with the motor's gain as given, so that a key is checked and documented
  // whether or not the file has it; the designed default is redone once J is known.)
  const bool pi_has_kp = pi.has("kp"), pi_has_ki = pi.has("ki");
  const auto provisional = design_pi(setup.motor.model_gain(), wn);
  const double pi_kp = pi.get_double("kp", provisional.kp, Range::positive());
  const double pi_ki = pi.get_double("ki", provisional.ki, Range::non_negative());

  auto loaded = read_load(root.section("load"), path, sc.gear, target.size_mm, target.number);
  setup.load = loaded.load;
  sc.dem_load = loaded.dem;
  sc.load_sweep_path = loaded.sweep;

  // The mill's inertia: the drum of a sweep's base config, the construction, the charge.
  MillConstruction construction;
  bool fill_charge = true;
  if (has_mill) {
    const auto mill = root.section("mill");
    if (mill.has("sweep")) {
      sc.mill_sweep_path = resolve(mill.get_string("sweep", ""), path);
    } else if (!sc.load_sweep_path.empty()) {
      sc.mill_sweep_path = sc.load_sweep_path;  // the sweep the load came from
    } else {
      throw InputError(mill.where("sweep") +
                       ": [mill] needs the sweep config whose drum and charge it is (or a DEM "
                       "load naming one: [load] sweep)");
    }
    construction = read_construction(mill);
    fill_charge = mill.get_string("charge", "fill", {"fill", "none"}) == "fill";
  }

  const auto sol = root.section("solver");
  setup.solver.rel_tol = sol.get_double("rel_tol", 1e-8, Range::positive());
  setup.solver.abs_tol = sol.get_double("abs_tol", 1e-8, Range::positive());
  setup.solver.max_steps = sol.get_int("max_steps", 100000, 1);
  setup.solver.reinit_each_sample = sol.get_bool("reinit_each_sample", true);

  const auto met = root.section("metrics");
  sc.metrics.band_fraction = met.get_double("band_fraction", 0.02, Range{0.0, 1.0, true, false});
  sc.metrics.steady_window_s = met.get_double("steady_window_s", 0.2, Range::positive());
  sc.metrics.recovery_band_fraction =
      met.get_double("recovery_band_fraction", 0.002, Range{0.0, 1.0, true, false});
  cfg.reject_unknown_keys();

  // Overrides from the command line.
  if (overrides.controller) {
    const ControllerKind kind = controller_from_string(*overrides.controller);
    RunGains g{kind, {}, {}};
    for (const auto& r : sc.run_gains)
      if (r.kind == kind) g = r;
    sc.controllers = {kind};
    sc.run_gains = {g};
  }
  if (overrides.band_fraction) {
    if (!(*overrides.band_fraction > 0.0 && *overrides.band_fraction <= 1.0))
      throw InputError("--band must lie in (0, 1] (got " +
                       std::to_string(*overrides.band_fraction) + ")");
    sc.metrics.band_fraction = *overrides.band_fraction;
  }
  if (overrides.duration_s) {
    if (!(*overrides.duration_s > 0.0)) throw InputError("--duration must be > 0");
    setup.duration_s = *overrides.duration_s;
  }
  if (overrides.sample_period_s) {
    if (!(*overrides.sample_period_s > 0.0))
      throw InputError("--sample-period must be > 0 (got " +
                       std::to_string(*overrides.sample_period_s) + ")");
    setup.controller.sample_period_s = *overrides.sample_period_s;
  }
  if (direct && !overrides.model_path) {
    target.target_speed_rad_s = *direct;
    target.v_op_rad_s = *direct / target.gear_ratio;
  } else if (from_sweep && !overrides.model_path) {
    // The case's optimal speed as the sweep found it (Eq. 20 with the DEM's V_op).
    target.optimal_speeds_path = resolve(optimal_speeds, path);
    try {
      sc.dem_optimum = read_dem_optimum(target.optimal_speeds_path, target.size_mm, target.number);
    } catch (const InputError& e) {
      throw InputError(tgt.where("optimal_speeds") + ": " + e.what());
    }
    target.v_op_rad_s = sc.dem_optimum->omega_rad_s;
    target.target_speed_rad_s = target.gear_ratio * target.v_op_rad_s;
  } else {
    target.model_path =
        overrides.model_path ? fs::path(*overrides.model_path) : resolve(model_name, path);
    target.target_speed_rad_s = target_from_model(target.model_path, target.size_mm, target.number,
                                                  target.gear_ratio, &target.inside_design_region);
    target.v_op_rad_s = target.target_speed_rad_s / target.gear_ratio;
  }
  setup.target_speed = target.target_speed_rad_s;
  if (start_at_target) setup.initial_speed = setup.target_speed;

  // The steady load at the target is measured, never extrapolated: its mill speed must lie
  // inside the DEM table (the start of a run may lie below it; the end value is held there).
  if (sc.dem_load) {
    const auto& curve = *sc.dem_load->curve;
    const double w_mill = sc.gear.mill_speed(setup.target_speed / setup.motor.frame_factor());
    if (!curve.inside(w_mill)) {
      std::ostringstream msg;
      msg << root.section("load").where("file") << ": the target turns the mill at " << w_mill
          << " rad/s, outside the DEM table's speeds " << curve.min_speed() << "–"
          << curve.max_speed() << " rad/s: the steady load would not be measured. Add speeds "
          << "to the sweep, or choose a target inside the table";
      throw InputError(msg.str());
    }
  }

  // A motor sized for the load at the target (mechanical frame, checked above).
  if (sized) {
    // The nominal load at the target (before any step: a disturbance is the overload's
    // business, and every scenario of the same case gets the same motor).
    const double w_op = setup.target_speed;
    const double t_op = std::abs(setup.load.torque(0.0, w_op));
    const double t_start = setup.load.peak_torque(0.0, w_op, nullptr, false);
    try {
      sc.sized_motor =
          size_motor(*sc.sizing_rule, t_op, t_start, w_op, setup.motor.voltage_limit_v);
    } catch (const InputError& e) {
      throw InputError(path.string() + ": " + e.what());
    }
    const MotorParams& m = sc.sized_motor->motor;
    setup.motor.pole_pairs = m.pole_pairs;
    setup.motor.flux_wb = m.flux_wb;
    setup.motor.inductance_h = m.inductance_h;
    setup.motor.resistance_ohm = m.resistance_ohm;
    setup.motor.current_limit_a = m.current_limit_a;
    setup.motor.max_speed_rad_s = m.max_speed_rad_s;
    setup.motor.inertia_kg_m2 = rotor_inertia.value_or(m.inertia_kg_m2);
  } else if (has_mill) {
    setup.motor.inertia_kg_m2 = rotor_inertia.value_or(0.01);  // the paper's J as the rotor
  }
  if (has_mill) {
    const auto sweep_cfg = sweep::read_sweep_config(sc.mill_sweep_path);
    std::optional<ChargeInertia> charge;
    if (fill_charge) charge = charge_inertia_from_fill(sweep_cfg, target.size_mm, target.number);
    try {
      sc.inertia = mill_inertia(sweep_cfg.base_mill.drum, construction, charge ? &*charge : nullptr,
                                sc.gear, setup.motor.inertia_kg_m2);
    } catch (const InputError& e) {
      throw InputError(path.string() + ": " + e.what());
    }
    setup.motor.inertia_kg_m2 = sc.inertia->motor_kg_m2;
  }
  const auto designed = design_pi(setup.motor.model_gain(), wn);
  setup.controller.pi.kp = pi_has_kp ? pi_kp : designed.kp;
  setup.controller.pi.ki = pi_has_ki ? pi_ki : designed.ki;

  sc.metrics.disturbance_time_s = setup.load.disturbance_time();
  if (sc.metrics.disturbance_time_s >= setup.duration_s) sc.metrics.disturbance_time_s = -1.0;
  sc.config_hash = io::content_hash(cfg.text() + effective_overrides(overrides));

  // Validate every run before any starts.
  for (const auto kind : sc.controllers) {
    try {
      setup_for(sc, kind).validate();
    } catch (const InputError& e) {
      throw InputError(path.string() + ": " + e.what());
    }
  }
  return sc;
}

SimulationSetup setup_for(const Scenario& scenario, ControllerKind kind) {
  SimulationSetup s = scenario.setup;
  s.controller.kind = kind;
  for (const auto& g : scenario.run_gains) {
    if (g.kind != kind) continue;
    for (const auto& [key, v] : g.smc_keys) {
      if (key == "c") s.controller.smc.c = v;
      if (key == "k") s.controller.smc.k = v;
      if (key == "epsilon") s.controller.smc.epsilon = v;
      if (key == "boundary_layer") s.controller.smc.boundary_layer = v;
    }
    for (const auto& [key, v] : g.pi_keys) {
      if (key == "kp") s.controller.pi.kp = v;
      if (key == "ki") s.controller.pi.ki = v;
    }
    break;
  }
  return s;
}

double scenario_peak_load(const Scenario& scenario, double* at_rad_s) {
  const auto& s = scenario.setup;
  const double k = s.motor.frame_factor();
  return s.load.peak_torque(s.initial_speed / k, s.target_speed / k, at_rad_s);
}

std::string reach_verdict(const Scenario& scenario, const MotorParams& motor) {
  MotorParams m = motor;
  // The target in the other motor's frame: the same shaft speed.
  const double w_mech = scenario.setup.target_speed / scenario.setup.motor.frame_factor();
  double at = 0.0;
  const double peak = scenario_peak_load(scenario, &at);
  try {
    check_reachable(m, w_mech * m.frame_factor(), peak, at);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace sagmill::control
