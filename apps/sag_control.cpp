// sag_control: the SAG mill's PMSM drive under sliding mode (or PI) speed control, the
// plant integrated by CVODE between controller samples (the paper's §4).
//   sag_control run SCENARIO.toml [--json] [--out DIR [--force]] [--trace-rows N] ...
//   sag_control tune SCENARIO.toml [--json] [--max-evals N] [--algorithm NAME] ...
//   sag_control inertia SCENARIO.toml [--json]   the mill's inertia, part by part
//   sag_control size SCENARIO.toml [--json]      the sized motor beside the paper's, and
//                                                the reach of each on the scenario's load
// docs/control.md is the user guide, docs/security.md the exit codes and output policy.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app_common.hpp"
#include "sagmill/control/metrics.hpp"
#include "sagmill/control/scenario.hpp"
#include "sagmill/control/simulation.hpp"
#include "sagmill/control/tuning.hpp"
#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/output_folder.hpp"
#include "sagmill/io/provenance.hpp"

namespace {

namespace ctl = sagmill::control;
namespace fs = std::filesystem;
constexpr const char* kTool = "sag_control";

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json stats_json(const ctl::SolverStats& s) {
  return {{"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"jac_evals", s.jac_evals},
          {"linear_setups", s.linear_setups},
          {"error_test_fails", s.error_test_fails},
          {"nonlinear_iters", s.nonlinear_iters},
          {"nonlinear_conv_fails", s.nonlinear_conv_fails},
          {"restarts", s.reinits}};
}

nlohmann::json gains_json(const ctl::SmcGains& g) {
  return {{"c", g.c}, {"k", g.k}, {"epsilon", g.epsilon}, {"boundary_layer", g.boundary_layer}};
}

nlohmann::json motor_json(const ctl::MotorParams& m) {
  return {{"pole_pairs", m.pole_pairs},
          {"flux_wb", m.flux_wb},
          {"inductance_h", m.inductance_h},
          {"resistance_ohm", m.resistance_ohm},
          {"inertia_kg_m2", m.inertia_kg_m2},
          {"viscous_friction_n_m_s", m.viscous_friction_n_m_s},
          {"current_limit_a", m.current_limit_a},
          {"voltage_limit_v", m.voltage_limit_v},
          {"max_speed_rad_s", m.max_speed_rad_s},
          {"torque_constant_n_m_a", m.torque_constant()},
          {"max_torque_n_m", m.torque_constant() * m.current_limit_a}};
}

nlohmann::json inertia_json(const ctl::MillInertia& in) {
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& p : in.parts) {
    parts.push_back({{"name", p.name},
                     {"count", p.count},
                     {"mass_kg", p.mass_kg},
                     {"radius_of_gyration_m", p.radius_of_gyration_m},
                     {"mill_kg_m2", p.mill_kg_m2},
                     {"motor_kg_m2", p.motor_kg_m2},
                     {"model", p.model}});
  }
  return {{"parts", parts},
          {"mill_kg_m2", in.mill_kg_m2},
          {"mill_referred_kg_m2", in.gear.motor_inertia(in.mill_kg_m2)},
          {"rotor_kg_m2", in.rotor_kg_m2},
          {"motor_kg_m2", in.motor_kg_m2},
          {"gear_ratio", in.gear.ratio}};
}

nlohmann::json sized_json(const ctl::SizedMotor& s) {
  return {{"load_torque_n_m", s.load_torque_n_m},
          {"start_torque_n_m", s.start_torque_n_m},
          {"start_governs", s.start_governs},
          {"rated_torque_n_m", s.rated_torque_n_m},
          {"rated_speed_rad_s", s.rated_speed_rad_s},
          {"rated_power_w", s.rated_power_w},
          {"rated_current_a", s.rated_current_a},
          {"max_torque_n_m", s.max_torque_n_m},
          {"torque_constant_n_m_a", s.torque_constant_n_m_a},
          {"rated_frequency_hz", s.rated_frequency_hz},
          {"back_emf_at_max_speed_v", s.back_emf_at_max_speed_v},
          {"voltage_at_max_speed_v", s.voltage_at_max_speed_v},
          {"voltage_at_rated_v", s.voltage_at_rated_v},
          {"rotor_radius_m", s.rotor_radius_m},
          {"rotor_length_m", s.rotor_length_m},
          {"rotor_inertia_kg_m2", s.rotor_inertia_kg_m2},
          {"motor", motor_json(s.motor)}};
}

// The load at the target and at its largest on the way (motor shaft and, for a DEM load,
// the mill).
nlohmann::json load_json(const ctl::Scenario& sc) {
  const auto& s = sc.setup;
  const double wm = s.target_speed / s.motor.frame_factor();
  double at = 0.0;
  const double peak = ctl::scenario_peak_load(sc, &at);
  nlohmann::json j = {{"kind", static_cast<int>(s.load.kind())},
                      {"at_target_motor_n_m", s.load.torque(0.0, wm)},
                      {"peak_motor_n_m", peak},
                      {"peak_at_motor_rad_s", std::isfinite(at) ? nlohmann::json(at) : nullptr}};
  if (sc.dem_load) {
    const auto& d = *sc.dem_load;
    const auto& c = *d.curve;
    const double w_mill = sc.gear.mill_speed(wm);
    j["dem"] = {{"file", d.file.string()},
                {"provenance", d.provenance.line},
                {"config_hash", d.provenance.config_hash},
                {"size_mm", d.size_mm},
                {"number", d.number},
                {"points", d.points},
                {"skipped", d.skipped},
                {"speeds_rad_s", {c.min_speed(), c.max_speed()}},
                {"interpolation", ctl::to_string(c.interpolation())},
                {"k_sigma", s.load.k_sigma()},
                {"at_target_mill_n_m", c.torque(w_mill, s.load.k_sigma())},
                {"at_target_mill_err_n_m", c.torque_err(w_mill)}};
  }
  return j;
}

nlohmann::json scenario_json(const ctl::Scenario& sc) {
  const auto& s = sc.setup;
  const auto& t = sc.target;
  return {
      {"name", sc.name},
      {"description", sc.description},
      {"source", sc.source.string()},
      {"duration_s", s.duration_s},
      {"sample_period_s", s.controller.sample_period_s},
      {"initial_speed_rad_s", s.initial_speed},
      {"speed_frame", s.motor.frame == ctl::SpeedFrame::kElectrical ? "electrical" : "mechanical"},
      {"pole_pairs", s.motor.pole_pairs},
      {"model_gain_M", s.motor.model_gain()},
      {"current_loop", s.current_loop.mode == ctl::CurrentMode::kIdeal ? "ideal" : "pi"},
      {"smc", gains_json(s.controller.smc)},
      {"pi", {{"kp", s.controller.pi.kp}, {"ki", s.controller.pi.ki}}},
      {"target",
       {{"model", t.model_path.string()},
        {"size_mm", t.size_mm},
        {"number", t.number},
        {"gear_ratio", t.gear_ratio},
        {"v_op_rad_s", t.v_op_rad_s},
        {"paper_v_op_rad_s", optional_json(t.paper_v_op_rad_s)},
        {"target_speed_rad_s", t.target_speed_rad_s},
        {"paper_target_speed_rad_s", optional_json(t.paper_target_rad_s)},
        {"optimal_speeds", t.optimal_speeds_path.string()},
        {"inside_design_region", t.inside_design_region}}},
      {"gear", {{"ratio", sc.gear.ratio}, {"efficiency", sc.gear.efficiency}}},
      {"motor", motor_json(s.motor)},
      {"load", load_json(sc)},
      {"inertia", sc.inertia ? inertia_json(*sc.inertia) : nlohmann::json(nullptr)},
      {"sized_motor", sc.sized_motor ? sized_json(*sc.sized_motor) : nlohmann::json(nullptr)},
  };
}

std::string series_csv(const ctl::TimeSeries& s, const std::string& hash, const std::string& what,
                       std::size_t stride, std::size_t samples) {
  sagmill::io::CsvWriter w({"t_s", "speed_rad_s", "target_rad_s", "omega_m_rad_s", "iq_ref_a",
                            "id_a", "iq_a", "torque_e_n_m", "torque_load_n_m", "surface", "vd_v",
                            "vq_v"});
  w.comment(sagmill::io::provenance_comment(kTool, hash).substr(2));
  w.comment(what);
  if (stride > 1) {
    w.comment("every " + std::to_string(stride) + "th of the " + std::to_string(samples + 1) +
              " samples, and the last (--trace-rows); the metrics are of every sample");
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    w.row(std::vector<double>{s.t[i], s.speed[i], s.target[i], s.omega_m[i], s.iq_ref[i], s.id[i],
                              s.iq[i], s.torque_e[i], s.torque_load[i], s.surface[i], s.vd[i],
                              s.vq[i]});
  }
  return w.str();
}

std::string fmt(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The load, the inertia and the motor of a scenario that has them (DEM load, [mill],
// [motor.sizing]), and the reach: the largest load on the way against the motor's T_max.
void print_drive(const ctl::Scenario& sc) {
  const auto& s = sc.setup;
  const auto& m = s.motor;
  const double wm = s.target_speed / m.frame_factor();
  if (sc.dem_optimum) {
    std::printf("target: V_op = %.4f +- %.4f rad/s, the sweep's optimum of the case (%s)\n",
                sc.dem_optimum->omega_rad_s, sc.dem_optimum->omega_err_rad_s,
                sc.target.optimal_speeds_path.string().c_str());
  }
  if (sc.dem_load) {
    const auto& d = *sc.dem_load;
    const auto& c = *d.curve;
    const double w_mill = sc.gear.mill_speed(wm);
    std::printf(
        "load: DEM torque of (size %.4g mm, number %zu) from %s (%s; %zu points, "
        "%.4g-%.4g rad/s, %s, T + %.3g sigma, held outside)\n",
        d.size_mm, d.number, d.file.string().c_str(), d.provenance.line.c_str(), d.points,
        c.min_speed(), c.max_speed(), ctl::to_string(c.interpolation()).c_str(), s.load.k_sigma());
    std::printf(
        "load at the target: mill %.4f rad/s, T_mill = %.4g +- %.3g kN m -> motor %.4g "
        "rad/s, T_motor = %.5g N m (gear n = %.4g, efficiency %.4g)\n",
        w_mill, 1e-3 * c.torque(w_mill, s.load.k_sigma()), 1e-3 * c.torque_err(w_mill), wm,
        s.load.torque(0.0, wm), sc.gear.ratio, sc.gear.efficiency);
  }
  if (sc.inertia || sc.sized_motor) {
    std::printf(
        "motor%s: p = %d, psi = %.4g Wb, L = %.4g mH, R = %.4g ohm, K_t = %.4g N m/A, "
        "i_max = %.4g A (T_max = %.5g N m), |v| <= %.4g V, J = %.5g kg m^2%s\n",
        sc.sized_motor ? " (sized for the load, [motor.sizing])" : "", m.pole_pairs, m.flux_wb,
        1e3 * m.inductance_h, m.resistance_ohm, m.torque_constant(), m.current_limit_a,
        m.torque_constant() * m.current_limit_a, m.voltage_limit_v, m.inertia_kg_m2,
        sc.inertia ? " (rotor + mill / n^2: sag_control inertia)" : "");
    double at = 0.0;
    const double peak = ctl::scenario_peak_load(sc, &at);
    std::printf("reach: the load's largest torque on the way is %.5g N m", peak);
    if (std::isfinite(at)) std::printf(" (at %.4g rad/s)", at);
    std::printf(" against T_max = %.5g N m: %.4g N m left to accelerate J (%.3g rad/s^2)\n",
                m.torque_constant() * m.current_limit_a,
                m.torque_constant() * m.current_limit_a - peak,
                (m.torque_constant() * m.current_limit_a - peak) / m.inertia_kg_m2);
  }
}

void print_target(const ctl::Scenario& sc) {
  const auto& t = sc.target;
  std::printf("%s\n", sagmill::io::provenance_comment(kTool, sc.config_hash).c_str());
  std::printf("scenario %s: %s\n", sc.name.c_str(), sc.description.c_str());
  if (!t.model_path.empty()) {
    std::printf("target: V_op(size %.4g mm, number %.6g) = %.4f rad/s from %s%s\n", t.size_mm,
                t.number, t.v_op_rad_s, t.model_path.string().c_str(),
                t.inside_design_region ? "" : " (OUTSIDE the model's design region)");
  }
  std::printf("target: w0 = %.4g x %.4f = %.4f rad/s (%s frame, M = %.6g)", t.gear_ratio,
              t.v_op_rad_s, t.target_speed_rad_s,
              sc.setup.motor.frame == ctl::SpeedFrame::kElectrical ? "electrical" : "mechanical",
              sc.setup.motor.model_gain());
  if (t.paper_target_rad_s) {
    std::printf("; paper states %.4f rad/s", *t.paper_target_rad_s);
    if (t.paper_v_op_rad_s) std::printf(" (V_op %.4f)", *t.paper_v_op_rad_s);
    std::printf(", difference %+.4f rad/s", t.target_speed_rad_s - *t.paper_target_rad_s);
  }
  std::printf("\n");
  print_drive(sc);
}

// A progress line on a terminal for runs that take more than a second: simulated time, at
// most four times a second.
class Progress {
 public:
  explicit Progress(bool on) : on_(on) {}
  // Also where a noted SIGINT/SIGTERM stops the run (between samples).
  std::function<void(double, double)> callback(const std::string& what) {
    start_ = Clock::now();
    last_ = start_;
    what_ = what;
    return [this](double t, double duration) {
      if (const int sig = sagmill::app::interrupt_signal()) {
        done();
        throw sagmill::app::Interrupted("interrupted by signal " + std::to_string(sig) +
                                        " at t = " + std::to_string(t) + " s of " + what_ +
                                        "; nothing was written");
      }
      if (!on_) return;
      const auto now = Clock::now();
      if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(250))
        return;
      last_ = now;
      shown_ = true;
      std::fprintf(stderr, "\rsag_control: %s t = %.3f of %.3f s (%3.0f %%)   ", what_.c_str(), t,
                   duration, 100.0 * t / duration);
      std::fflush(stderr);
    };
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  bool shown_ = false;
  Clock::time_point start_, last_;
  std::string what_;
};

std::vector<std::string> scenario_outputs(const std::string& name) {
  // The app's own files and the plots scripts/plot_control.py draws from them.
  std::vector<std::string> files{name + "_metrics.json", name + "_speed.png", name + "_steady.png"};
  for (const auto& c : ctl::controller_names())
    files.push_back(name + "_" + c + ".csv");
  return files;
}

int cmd_run(const std::string& path, const ctl::ScenarioOverrides& ov, bool json,
            const std::optional<std::string>& out_arg, bool force, std::size_t trace_rows,
            bool quiet) {
  if (trace_rows == 1) {
    throw sagmill::InputError("--trace-rows 1: a trace needs its first and last sample (0: all)");
  }
  const auto sc = ctl::load_scenario(path, ov);  // every key and run checked
  sagmill::app::catch_interrupts();  // stops between samples, before anything is written
  // The output folder before any simulation: refused, or made and proven writable.
  std::optional<sagmill::io::OutputFolder> folder;
  if (out_arg) {
    folder.emplace(*out_arg, sagmill::io::OutputPolicy{"--out", scenario_outputs(sc.name), force,
                                                       "--force", ""});
    folder->prepare();
  }
  const std::string out_dir = out_arg.value_or("");
  Progress progress(!quiet && isatty(fileno(stderr)));
  nlohmann::json doc = {{"generator", sagmill::io::provenance_json(kTool, sc.config_hash)},
                        {"scenario", scenario_json(sc)},
                        {"runs", nlohmann::json::array()}};
  if (!json) {
    print_target(sc);
    std::printf("%-15s %8s %8s %8s %10s %10s %9s %8s %8s %8s %8s %8s | %7s %7s %5s %5s %7s %8s\n",
                "controller", "rise[s]", "settle", "over[%]", "sse[r/s]", "chat_pp", "iq_pp[A]",
                "IAE", "ISE", "ITAE", "effort", "recov[s]", "steps", "rhs", "jac", "etf", "nni",
                "wall[s]");
  }
  std::vector<std::pair<fs::path, std::string>> files;
  for (const auto kind : sc.controllers) {
    ctl::SimulationOptions options;
    options.metrics = &sc.metrics;  // of every sample, as the run goes
    // The trace is kept only to be written, and then bounded (memory and file size).
    options.max_trace_rows = out_dir.empty() ? 2 : trace_rows;
    options.progress = progress.callback(ctl::to_string(kind));
    const auto r = ctl::simulate(ctl::setup_for(sc, kind), options);
    progress.done();
    const auto& m = *r.metrics;
    nlohmann::json run = {{"controller", ctl::to_string(kind)},
                          {"target_speed_rad_s", sc.target.target_speed_rad_s},
                          {"paper_target_speed_rad_s", optional_json(sc.target.paper_target_rad_s)},
                          {"cvode", stats_json(r.stats)},
                          {"samples", r.samples},
                          {"wall_time_s", r.wall_time_s}};
    run.update(ctl::metrics_json(m));
    if (!out_dir.empty()) {
      const fs::path csv = fs::path(out_dir) / (sc.name + "_" + ctl::to_string(kind) + ".csv");
      run["csv"] = csv.string();
      run["trace_rows"] = r.series.size();
      run["trace_stride"] = r.trace_stride;
      files.emplace_back(csv,
                         series_csv(r.series, sc.config_hash,
                                    "scenario " + sc.name + ", controller " + ctl::to_string(kind) +
                                        "; speed and target in the controlled frame",
                                    r.trace_stride, r.samples));
    }
    doc["runs"].push_back(run);
    if (!json) {
      const auto& s = r.stats;
      std::printf(
          "%-15s %8s %8s %8s %10s %10s %9s %8s %8s %8s %8s %8s | %7ld %7ld %5ld %5ld %7ld %8.3f\n",
          ctl::to_string(kind).c_str(), fmt(m.rise_time_s).c_str(), fmt(m.settling_time_s).c_str(),
          fmt(m.overshoot_pct, "%.3f").c_str(), fmt(m.steady_state_error, "%.2e").c_str(),
          fmt(m.chattering_pp, "%.2e").c_str(), fmt(m.iq_ripple_pp, "%.2e").c_str(),
          fmt(m.iae).c_str(), fmt(m.ise).c_str(), fmt(m.itae).c_str(),
          fmt(m.control_effort).c_str(), fmt(m.recovery_time_s).c_str(), s.steps, s.rhs_evals,
          s.jac_evals, s.error_test_fails, s.nonlinear_iters, r.wall_time_s);
    }
  }
  if (!out_dir.empty()) {
    const fs::path metrics = fs::path(out_dir) / (sc.name + "_metrics.json");
    files.emplace_back(metrics, doc.dump(2) + "\n");
    const sagmill::app::DeferInterrupts whole;  // not noted during the writes: all or none
    for (const auto& [p, text] : files)
      sagmill::io::write_file_atomically(p, text);
    if (!json) std::printf("wrote %zu files to %s\n", files.size(), out_dir.c_str());
  }
  if (json) std::cout << doc.dump(2) << '\n';
  return 0;
}

int cmd_tune(const std::string& path, const ctl::ScenarioOverrides& ov, bool json,
             const ctl::TuneOptions& options) {
  sagmill::app::exit_on_interrupt(kTool);  // tune writes no file: stopped at once
  auto overrides = ov;
  if (!overrides.controller) overrides.controller = "improved";
  const auto sc = ctl::load_scenario(path, overrides);
  const auto setup = ctl::setup_for(sc, sc.controllers.front());
  const auto r = ctl::tune_controller(setup, sc.metrics, options);
  const bool pi = r.kind == ctl::ControllerKind::kPi;
  auto pi_json = [](const ctl::PiGains& g) { return nlohmann::json{{"kp", g.kp}, {"ki", g.ki}}; };
  if (json) {
    nlohmann::json doc = {{"generator", sagmill::io::provenance_json(kTool, sc.config_hash)},
                          {"scenario", scenario_json(sc)},
                          {"controller", ctl::to_string(sc.controllers.front())},
                          {"objective", "itae + chattering_weight * chattering_pp_rad_s"},
                          {"chattering_weight", options.chattering_weight},
                          {"bounds", pi ? nlohmann::json{{"lower", pi_json(r.pi_lower)},
                                                         {"upper", pi_json(r.pi_upper)}}
                                        : nlohmann::json{{"lower", gains_json(options.lower)},
                                                         {"upper", gains_json(options.upper)}}},
                          {"algorithm", options.algorithm},
                          {"nlopt_result", r.nlopt_result},
                          {"evaluations", r.evaluations},
                          {"before",
                           {{"gains", pi ? pi_json(r.pi_initial) : gains_json(r.initial)},
                            {"objective", r.objective_before}}},
                          {"after",
                           {{"gains", pi ? pi_json(r.pi_best) : gains_json(r.best)},
                            {"objective", r.objective_after}}}};
    doc["before"].update(ctl::metrics_json(r.before));
    doc["after"].update(ctl::metrics_json(r.after));
    std::cout << doc.dump(2) << '\n';
    return 0;
  }
  print_target(sc);
  std::printf("tune %s: %s, %d evaluations, result %s\n",
              ctl::to_string(sc.controllers.front()).c_str(), options.algorithm.c_str(),
              r.evaluations, r.nlopt_result.c_str());
  std::printf("objective = ITAE + %.4g x chattering_pp\n", options.chattering_weight);
  if (pi) {
    std::printf("bounds: kp %.4g-%.4g, ki %.4g-%.4g\n", r.pi_lower.kp, r.pi_upper.kp, r.pi_lower.ki,
                r.pi_upper.ki);
    std::printf("%-7s %10s %10s | %10s %8s %8s %10s %10s %10s %9s\n", "", "kp", "ki", "objective",
                "rise[s]", "settle", "over[%]", "chat_pp", "ITAE", "peak_iq");
  } else {
    std::printf("%-7s %9s %9s %9s | %10s %8s %8s %10s %10s %10s %9s\n", "", "c", "k", "epsilon",
                "objective", "rise[s]", "settle", "over[%]", "chat_pp", "ITAE", "peak_iq");
  }
  for (int i = 0; i < 2; ++i) {
    const auto& m = i == 0 ? r.before : r.after;
    const char* label = i == 0 ? "before" : "after";
    if (pi) {
      const auto& g = i == 0 ? r.pi_initial : r.pi_best;
      std::printf("%-7s %10.4g %10.4g |", label, g.kp, g.ki);
    } else {
      const auto& g = i == 0 ? r.initial : r.best;
      std::printf("%-7s %9.4g %9.4g %9.4g |", label, g.c, g.k, g.epsilon);
    }
    std::printf(" %10.4g %8s %8s %10s %10s %10s %9s\n",
                i == 0 ? r.objective_before : r.objective_after, fmt(m.rise_time_s).c_str(),
                fmt(m.settling_time_s).c_str(), fmt(m.overshoot_pct, "%.3f").c_str(),
                fmt(m.chattering_pp, "%.2e").c_str(), fmt(m.itae).c_str(), fmt(m.peak_iq).c_str());
  }
  return 0;
}

int cmd_inertia(const std::string& path, const ctl::ScenarioOverrides& ov, bool json) {
  const auto sc = ctl::load_scenario(path, ov);
  if (!sc.inertia) {
    throw sagmill::InputError(path +
                              ": no [mill] section: the scenario gives the inertia as "
                              "motor.inertia_kg_m2 = " +
                              std::to_string(sc.setup.motor.inertia_kg_m2) +
                              " kg m^2 and computes none");
  }
  const auto& in = *sc.inertia;
  if (json) {
    nlohmann::json doc = {{"generator", sagmill::io::provenance_json(kTool, sc.config_hash)},
                          {"scenario", sc.name},
                          {"sweep", sc.mill_sweep_path.string()},
                          {"inertia", inertia_json(in)}};
    std::cout << doc.dump(2) << '\n';
    return 0;
  }
  std::printf("%s\n", sagmill::io::provenance_comment(kTool, sc.config_hash).c_str());
  std::printf("mill inertia of %s: the drum of %s's base config, gear n = %.4g\n", sc.name.c_str(),
              sc.mill_sweep_path.string().c_str(), in.gear.ratio);
  const double n2 = in.gear.ratio * in.gear.ratio;
  std::printf("%-20s %6s %12s %8s %14s %14s %7s  %s\n", "part", "count", "mass[kg]", "r_g[m]",
              "I_mill[kg m2]", "I_motor[kg m2]", "share", "model");
  for (const auto& p : in.parts) {
    std::printf("%-20s %6zu %12.6g %8.4f %14.6g %14.6g %6.2f%%  %s\n", p.name.c_str(), p.count,
                p.mass_kg, p.radius_of_gyration_m, p.mill_kg_m2, p.motor_kg_m2,
                100.0 * p.motor_kg_m2 / in.motor_kg_m2, p.model.c_str());
  }
  double mass = 0.0;
  for (const auto& p : in.parts)
    mass += p.mass_kg;
  std::printf("%-20s %6s %12.6g %8s %14.6g %14.6g %6.2f%%  / n^2 = / %.6g\n", "mill", "", mass, "",
              in.mill_kg_m2, in.mill_kg_m2 / n2, 100.0 * in.mill_kg_m2 / n2 / in.motor_kg_m2, n2);
  std::printf("%-20s %6s %12s %8s %14s %14.6g %6.2f%%\n", "motor rotor", "", "", "", "",
              in.rotor_kg_m2, 100.0 * in.rotor_kg_m2 / in.motor_kg_m2);
  std::printf("%-20s %6s %12s %8s %14s %14.6g %6.2f%%  (motor.inertia_kg_m2 of the run)\n",
              "at the motor shaft", "", "", "", "", in.motor_kg_m2, 100.0);
  return 0;
}

int cmd_size(const std::string& path, const ctl::ScenarioOverrides& ov, bool json) {
  const auto sc = ctl::load_scenario(path, ov);
  const auto& s = sc.setup;
  const double wm = s.target_speed / s.motor.frame_factor();
  // The sized motor: the scenario's, or the default rule's for its load and voltage limit.
  const ctl::SizingRule rule = sc.sizing_rule.value_or(ctl::SizingRule{});
  const ctl::SizedMotor sized = sc.sized_motor
                                    ? *sc.sized_motor
                                    : ctl::size_motor(rule, std::abs(s.load.torque(0.0, wm)),
                                                      s.load.peak_torque(0.0, wm, nullptr, false),
                                                      wm, s.motor.voltage_limit_v);
  ctl::MotorParams sized_motor = sized.motor;
  sized_motor.inertia_kg_m2 = sc.inertia ? sc.inertia->motor_kg_m2 : sized.rotor_inertia_kg_m2;
  sized_motor.viscous_friction_n_m_s = s.motor.viscous_friction_n_m_s;
  ctl::MotorParams paper;  // the paper's Eq. (32) and our chosen R, limits (docs/control.md)
  paper.frame = s.motor.frame;
  const std::string paper_verdict = ctl::reach_verdict(sc, paper);
  const std::string sized_verdict = ctl::reach_verdict(sc, sized_motor);
  double at = 0.0;
  const double peak = ctl::scenario_peak_load(sc, &at);
  if (json) {
    nlohmann::json doc = {
        {"generator", sagmill::io::provenance_json(kTool, sc.config_hash)},
        {"scenario", sc.name},
        {"target_motor_rad_s", wm},
        {"load_at_target_motor_n_m", s.load.torque(0.0, wm)},
        {"peak_load_motor_n_m", peak},
        {"peak_at_motor_rad_s", std::isfinite(at) ? nlohmann::json(at) : nullptr},
        {"sizing_rule",
         {{"torque_margin", rule.torque_margin},
          {"overload", rule.overload},
          {"speed_margin", rule.speed_margin},
          {"rated_frequency_hz", rule.rated_frequency_hz},
          {"reactance_pu", rule.reactance_pu},
          {"resistance_pu", rule.resistance_pu},
          {"voltage_headroom", rule.voltage_headroom},
          {"shear_stress_pa", rule.shear_stress_pa},
          {"rotor_length_to_diameter", rule.rotor_length_to_diameter},
          {"rotor_density_kg_m3", rule.rotor_density_kg_m3}}},
        {"sized", sized_json(sized)},
        {"paper_motor", motor_json(paper)},
        {"reach",
         {{"paper", paper_verdict.empty() ? nlohmann::json("ok") : nlohmann::json(paper_verdict)},
          {"sized",
           sized_verdict.empty() ? nlohmann::json("ok") : nlohmann::json(sized_verdict)}}}};
    std::cout << doc.dump(2) << '\n';
    return 0;
  }
  print_target(sc);
  std::printf(
      "sizing rule%s: torque margin %.3g, overload %.3g, speed margin %.3g, %.3g Hz, "
      "x = %.3g pu, r = %.3g pu, voltage headroom %.3g, rotor at %.3g kPa shear, l/d %.3g\n",
      sc.sizing_rule ? " ([motor.sizing])"
                     : " (the defaults: the scenario has no "
                       "[motor.sizing])",
      rule.torque_margin, rule.overload, rule.speed_margin, rule.rated_frequency_hz,
      rule.reactance_pu, rule.resistance_pu, rule.voltage_headroom, 1e-3 * rule.shear_stress_pa,
      rule.rotor_length_to_diameter);
  std::printf(
      "load at the target %.5g N m at %.5g rad/s (motor shaft); largest on the way %.5g N m",
      s.load.torque(0.0, wm), wm, peak);
  if (std::isfinite(at)) std::printf(" at %.4g rad/s", at);
  std::printf("\n");
  std::printf(
      "rating: T_r = %.3g x max(T_load(w_op) = %.5g, T_start / overload = %.5g / %.3g) "
      "N m: %s governs\n",
      rule.torque_margin, sized.load_torque_n_m, sized.start_torque_n_m, rule.overload,
      sized.start_governs ? "the start from rest" : "the load at the target");
  std::printf("%-34s %14s %14s\n", "", "paper's motor", "sized motor");
  auto row = [](const char* name, double a, double b, const char* f = "%14.5g") {
    std::printf("%-34s ", name);
    for (double v : {a, b}) {
      if (std::isfinite(v)) {
        std::printf(f, v);
      } else {
        std::printf("%14s", "-");
      }
      std::printf(" ");
    }
    std::printf("\n");
  };
  row("pole pairs p", paper.pole_pairs, sized.motor.pole_pairs, "%14.0f");
  row("flux psi [Wb]", paper.flux_wb, sized.motor.flux_wb);
  row("inductance L [mH]", 1e3 * paper.inductance_h, 1e3 * sized.motor.inductance_h);
  row("resistance R [ohm]", paper.resistance_ohm, sized.motor.resistance_ohm);
  row("K_t = 1.5 p psi [N m/A]", paper.torque_constant(), sized.motor.torque_constant());
  row("current limit i_max [A]", paper.current_limit_a, sized.motor.current_limit_a);
  row("T_max = K_t i_max [N m]", paper.torque_constant() * paper.current_limit_a,
      sized.max_torque_n_m);
  row("rated torque [N m]", std::nan(""), sized.rated_torque_n_m);
  row("rated current [A]", std::nan(""), sized.rated_current_a);
  row("rated speed [rad/s]", std::nan(""), sized.rated_speed_rad_s);
  row("rated power [kW]", std::nan(""), 1e-3 * sized.rated_power_w);
  row("rated electrical frequency [Hz]", std::nan(""), sized.rated_frequency_hz);
  row("max speed [rad/s] (- : no rating)",
      paper.max_speed_rad_s > 0.0 ? paper.max_speed_rad_s : std::nan(""),
      sized.motor.max_speed_rad_s);
  row("voltage limit |v_dq| [V]", paper.voltage_limit_v, sized.motor.voltage_limit_v);
  row("back-EMF at max speed [V]", std::nan(""), sized.back_emf_at_max_speed_v);
  row("|v_dq| at max speed, i_max [V]", std::nan(""), sized.voltage_at_max_speed_v);
  row("|v_dq| at rated speed, current [V]", std::nan(""), sized.voltage_at_rated_v);
  row("rotor inertia [kg m^2]", paper.inertia_kg_m2, sized.rotor_inertia_kg_m2);
  row("J at the motor shaft [kg m^2]", paper.inertia_kg_m2, sized_motor.inertia_kg_m2);
  std::printf("reach of the paper's motor on this load: %s\n",
              paper_verdict.empty() ? "holds it" : ("REFUSED: " + paper_verdict).c_str());
  std::printf("reach of the sized motor on this load: %s\n",
              sized_verdict.empty() ? "holds it" : ("REFUSED: " + sized_verdict).c_str());
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "sag_control: PMSM drive of the SAG mill under sliding mode speed control "
      "(paper §4), plant integrated with SUNDIALS CVODE.\n"
      "Exit codes: 0 done, 1 a run failed, 2 bad input or usage (nothing written)."};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "print the version and exit");

  std::string scenario;
  bool json = false, force = false, quiet = false;
  std::optional<std::string> out_dir;
  std::size_t trace_rows = 100000;
  std::optional<std::string> controller, model;
  std::optional<double> duration, period, band;
  int threads = 1;
  auto add_common = [&](CLI::App* sub) {
    sub->add_option("scenario", scenario, "scenario TOML (data/scenarios/*.toml)")->required();
    sub->add_flag("--json", json, "print one JSON object instead of a table");
    sub->add_option("--controller", controller,
                    "run only this controller: traditional, improved, boundary_layer, pi");
    sub->add_option("--duration", duration, "simulated time (s), overrides the scenario");
    sub->add_option("--sample-period", period, "controller sample period (s)");
    sub->add_option("--band", band,
                    "settling band, a fraction of the target (overrides metrics.band_fraction)");
    sub->add_option("--model", model, "response-surface model file for the target speed");
    sub->add_flag("--quiet", quiet, "no progress line on a terminal");
    sub->add_option("--threads", threads,
                    "OpenMP threads of the DEM fill a [mill] charge needs (default 1)")
        ->check(CLI::Range(1, 1024));
  };
  auto* run_cmd = app.add_subcommand("run", "simulate every controller of a scenario");
  add_common(run_cmd);
  run_cmd->add_option("--out", out_dir, "write CSV time series and metrics JSON here");
  run_cmd->add_flag("--force", force, "replace this scenario's earlier outputs in --out");
  run_cmd
      ->add_option("--trace-rows", trace_rows,
                   "rows per CSV time series at most (every k-th sample and the last; 0: every "
                   "sample); the metrics are of every sample")
      ->capture_default_str();

  ctl::TuneOptions topt;
  auto* tune_cmd = app.add_subcommand(
      "tune", "NLopt search of the gains (SMC: c, k, epsilon; --controller pi: kp, ki)");
  add_common(tune_cmd);
  tune_cmd->add_option("--max-evals", topt.max_evaluations, "objective evaluations (runs)");
  tune_cmd->add_option("--chatter-weight", topt.chattering_weight,
                       "weight of chattering_pp (rad/s) in the objective");
  tune_cmd
      ->add_option("--algorithm", topt.algorithm,
                   "NLopt algorithm, derivative-free with bounds (LN_BOBYQA, LN_COBYLA, "
                   "LN_NELDERMEAD, LN_SBPLX, LN_NEWUOA_BOUND, GN_DIRECT_L, GN_CRS2_LM, "
                   "GN_ISRES, GN_ESCH)")
      ->capture_default_str();
  std::vector<double> cb{topt.lower.c, topt.upper.c}, kb{topt.lower.k, topt.upper.k},
      eb{topt.lower.epsilon, topt.upper.epsilon};
  tune_cmd->add_option("--c-range", cb, "bounds of c: LO HI")->expected(2);
  tune_cmd->add_option("--k-range", kb, "bounds of k: LO HI")->expected(2);
  tune_cmd->add_option("--epsilon-range", eb, "bounds of epsilon: LO HI")->expected(2);
  std::vector<double> kpb{0.0, 0.0}, kib{0.0, 0.0};
  tune_cmd
      ->add_option("--kp-range", kpb,
                   "PI: bounds of kp: LO HI (default: the start's kp / --pi-span, x --pi-span)")
      ->expected(2);
  tune_cmd->add_option("--ki-range", kib, "PI: bounds of ki: LO HI (default as kp)")->expected(2);
  tune_cmd->add_option("--pi-span", topt.pi_span, "PI: default bounds start / SPAN .. start x SPAN")
      ->capture_default_str();
  auto* inertia_cmd =
      app.add_subcommand("inertia", "the mill's moment of inertia, part by part ([mill])");
  add_common(inertia_cmd);
  auto* size_cmd = app.add_subcommand(
      "size", "the motor sized for the load beside the paper's, and the reach of each");
  add_common(size_cmd);
  if (const auto code = sagmill::app::parse_command_line(app, argc, argv)) return *code;
  if (version) {
    sagmill::app::print_version(kTool);
    return 0;
  }
  ctl::ScenarioOverrides ov{controller, duration, period, model, band};
  omp_set_num_threads(threads);  // the DEM fill of a [mill] charge: 1 thread unless asked
  if (*run_cmd) return cmd_run(scenario, ov, json, out_dir, force, trace_rows, quiet);
  if (*inertia_cmd) return cmd_inertia(scenario, ov, json);
  if (*size_cmd) return cmd_size(scenario, ov, json);
  if (*tune_cmd) {
    topt.lower.c = cb[0];
    topt.upper.c = cb[1];
    topt.lower.k = kb[0];
    topt.upper.k = kb[1];
    topt.lower.epsilon = eb[0];
    topt.upper.epsilon = eb[1];
    topt.pi_lower = {kpb[0], kib[0]};
    topt.pi_upper = {kpb[1], kib[1]};
    return cmd_tune(scenario, ov, json, topt);
  }
  std::cerr << app.help();
  return sagmill::app::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  return sagmill::app::run_guarded(kTool, [&] { return run(argc, argv); });
}
