#include "sagmill/control/scenario.hpp"

#include <cmath>
#include <sstream>

#include "sagmill/io/config.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/data_path.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/rsm/response_model.hpp"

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

MotorParams read_motor(const io::ConfigSection& s) {
  MotorParams m;
  m.pole_pairs = static_cast<int>(s.get_int("pole_pairs", 4, 1, 1000));
  m.flux_wb = s.get_double("flux_wb", 0.2, Range::positive());
  m.inductance_h = s.get_double("inductance_h", 1e-3, Range::positive());
  m.resistance_ohm = s.get_double("resistance_ohm", 0.5, Range::positive());
  m.inertia_kg_m2 = s.get_double("inertia_kg_m2", 0.01, Range::positive());
  m.viscous_friction_n_m_s = s.get_double("viscous_friction_n_m_s", 0.0, Range::non_negative());
  m.current_limit_a = s.get_double("current_limit_a", 20.0, Range::positive());
  m.voltage_limit_v = s.get_double("voltage_limit_v", 100.0, Range::positive());
  m.max_speed_rad_s = s.get_double("max_speed_rad_s", 0.0, Range::non_negative());
  m.frame = s.get_string("speed_frame", "electrical", {"electrical", "mechanical"}) == "mechanical"
                ? SpeedFrame::kMechanical
                : SpeedFrame::kElectrical;
  return m;
}

LoadTorque read_load(const io::ConfigSection& s, const fs::path& scenario, double gear_ratio) {
  const std::string type = s.get_string("type", "constant", {"constant", "step", "ramp", "table"});
  const double torque = s.get_double("torque_n_m", 0.0);
  if (type == "constant") return LoadTorque::constant(torque);
  if (type == "step") {
    return LoadTorque::step(torque, s.require_double("step_torque_n_m"),
                            s.get_double("step_time_s", 1.0, Range::non_negative()));
  }
  if (type == "ramp") {
    return LoadTorque::ramp(torque, s.require_double("ramp_to_n_m"),
                            s.get_double("ramp_start_s", 0.0, Range::non_negative()),
                            s.require_double("ramp_end_s", Range::positive()));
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
  // At the mill side: w_mill = w_m / n and T_motor = T_mill / n (lossless gear).
  const double xs = (at == "mill" && against == "speed") ? gear_ratio : 1.0;
  const double ys = at == "mill" ? 1.0 / gear_ratio : 1.0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    x.push_back(table.number(r, xi) * xs);
    y.push_back(table.number(r, yi) * ys);
  }
  return LoadTorque::table(against == "time" ? LoadKind::kTableTime : LoadKind::kTableSpeed,
                           std::move(x), std::move(y), file.string());
}

std::string effective_overrides(const ScenarioOverrides& o) {
  std::ostringstream s;
  s.precision(17);
  if (o.controller) s << "|controller=" << *o.controller;
  if (o.duration_s) s << "|duration_s=" << *o.duration_s;
  if (o.sample_period_s) s << "|sample_period_s=" << *o.sample_period_s;
  if (o.model_path) s << "|model=" << *o.model_path;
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

  for (const auto& run : root.section_array("run")) {
    sc.controllers.push_back(
        controller_from_string(run.get_string("controller", "improved", controller_names())));
  }
  if (sc.controllers.empty()) sc.controllers.push_back(ControllerKind::kImproved);

  // Target, Eq. (20).
  const auto tgt = root.section("target");
  auto& target = sc.target;
  target.gear_ratio = tgt.get_double("gear_ratio", 30.0, Range::positive());
  target.paper_target_rad_s = optional_double(tgt, "paper_target_rad_s", Range::any());
  target.paper_v_op_rad_s = optional_double(tgt, "paper_v_op_rad_s", Range::any());
  const auto direct = optional_double(tgt, "speed_rad_s", Range::any());
  const std::string model_name = tgt.get_string("model", "models/paper-eq13.json");
  target.size_mm = tgt.get_double("size_mm", 75.0, Range::positive());
  target.number = tgt.get_double("number", 10000.0, Range::positive());

  setup.motor = read_motor(root.section("motor"));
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
  // PI speed loop: explicit gains, or designed from a bandwidth (design_pi).
  const auto pi = ctl.section("pi");
  const double wn = pi.get_double("bandwidth_rad_s", 40.0, Range::positive());
  const auto designed = design_pi(setup.motor.model_gain(), wn);
  setup.controller.pi.kp = pi.get_double("kp", designed.kp, Range::positive());
  setup.controller.pi.ki = pi.get_double("ki", designed.ki, Range::non_negative());

  setup.load = read_load(root.section("load"), path, target.gear_ratio);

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
  if (overrides.controller) sc.controllers = {controller_from_string(*overrides.controller)};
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
  } else {
    target.model_path =
        overrides.model_path ? fs::path(*overrides.model_path) : resolve(model_name, path);
    target.target_speed_rad_s = target_from_model(target.model_path, target.size_mm, target.number,
                                                  target.gear_ratio, &target.inside_design_region);
    target.v_op_rad_s = target.target_speed_rad_s / target.gear_ratio;
  }
  setup.target_speed = target.target_speed_rad_s;
  if (start_at_target) setup.initial_speed = setup.target_speed;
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
  return s;
}

}  // namespace sagmill::control
