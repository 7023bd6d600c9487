// sag_control: the SAG mill's PMSM drive under sliding mode (or PI) speed control, the
// plant integrated by CVODE between controller samples (the paper's §4).
//   sag_control run SCENARIO.toml [--json] [--out DIR [--force]] [--trace-rows N] ...
//   sag_control tune SCENARIO.toml [--json] [--max-evals N] [--algorithm NAME] ...
// docs/control.md is the user guide, docs/security.md the exit codes and output policy.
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
        {"inside_design_region", t.inside_design_region}}},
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
  const auto r = ctl::tune_smc(setup, sc.metrics, options);
  if (json) {
    nlohmann::json doc = {
        {"generator", sagmill::io::provenance_json(kTool, sc.config_hash)},
        {"scenario", scenario_json(sc)},
        {"controller", ctl::to_string(sc.controllers.front())},
        {"objective", "itae + chattering_weight * chattering_pp_rad_s"},
        {"chattering_weight", options.chattering_weight},
        {"bounds", {{"lower", gains_json(options.lower)}, {"upper", gains_json(options.upper)}}},
        {"algorithm", options.algorithm},
        {"nlopt_result", r.nlopt_result},
        {"evaluations", r.evaluations},
        {"before", {{"gains", gains_json(r.initial)}, {"objective", r.objective_before}}},
        {"after", {{"gains", gains_json(r.best)}, {"objective", r.objective_after}}}};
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
  std::printf("%-7s %9s %9s %9s | %10s %8s %8s %10s %10s %10s\n", "", "c", "k", "epsilon",
              "objective", "rise[s]", "settle", "over[%]", "chat_pp", "ITAE");
  for (int i = 0; i < 2; ++i) {
    const auto& g = i == 0 ? r.initial : r.best;
    const auto& m = i == 0 ? r.before : r.after;
    std::printf("%-7s %9.4g %9.4g %9.4g | %10.4g %8s %8s %10s %10s %10s\n",
                i == 0 ? "before" : "after", g.c, g.k, g.epsilon,
                i == 0 ? r.objective_before : r.objective_after, fmt(m.rise_time_s).c_str(),
                fmt(m.settling_time_s).c_str(), fmt(m.overshoot_pct, "%.3f").c_str(),
                fmt(m.chattering_pp, "%.2e").c_str(), fmt(m.itae).c_str());
  }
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
  std::optional<double> duration, period;
  auto add_common = [&](CLI::App* sub) {
    sub->add_option("scenario", scenario, "scenario TOML (data/scenarios/*.toml)")->required();
    sub->add_flag("--json", json, "print one JSON object instead of a table");
    sub->add_option("--controller", controller,
                    "run only this controller: traditional, improved, boundary_layer, pi");
    sub->add_option("--duration", duration, "simulated time (s), overrides the scenario");
    sub->add_option("--sample-period", period, "controller sample period (s)");
    sub->add_option("--model", model, "response-surface model file for the target speed");
    sub->add_flag("--quiet", quiet, "no progress line on a terminal");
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
  auto* tune_cmd = app.add_subcommand("tune", "NLopt search of the SMC gains (c, k, epsilon)");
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
  if (const auto code = sagmill::app::parse_command_line(app, argc, argv)) return *code;
  if (version) {
    sagmill::app::print_version(kTool);
    return 0;
  }
  ctl::ScenarioOverrides ov{controller, duration, period, model};
  if (*run_cmd) return cmd_run(scenario, ov, json, out_dir, force, trace_rows, quiet);
  if (*tune_cmd) {
    topt.lower.c = cb[0];
    topt.upper.c = cb[1];
    topt.lower.k = kb[0];
    topt.upper.k = kb[1];
    topt.lower.epsilon = eb[0];
    topt.upper.epsilon = eb[1];
    return cmd_tune(scenario, ov, json, topt);
  }
  std::cerr << app.help();
  return sagmill::app::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  return sagmill::app::run_guarded(kTool, [&] { return run(argc, argv); });
}
