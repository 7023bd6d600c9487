#pragma once
// A scenario file (TOML, data/scenarios/*.toml): motor, current loop, controller
// gains, load, solver, metrics and the target speed w0 = n V_op(size, number)
// (Eq. 20) from a response-surface model file. See docs/control.md for every key.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sagmill/control/metrics.hpp"
#include "sagmill/control/simulation.hpp"

namespace sagmill::control {

struct TargetSpec {
  std::filesystem::path model_path;  ///< empty when the speed is given directly
  double size_mm = 0.0;
  double number = 0.0;
  double gear_ratio = 1.0;
  double v_op_rad_s = 0.0;                   ///< mill speed from the model
  double target_speed_rad_s = 0.0;           ///< gear ratio x V_op
  std::optional<double> paper_target_rad_s;  ///< what the paper states, if anything
  std::optional<double> paper_v_op_rad_s;
  bool inside_design_region = true;
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path source;
  SimulationSetup setup;  ///< setup.controller.kind is overwritten per run
  std::vector<ControllerKind> controllers;
  MetricsOptions metrics;
  TargetSpec target;
  std::string config_hash;  ///< content_hash of the file text + overrides
};

/// Command-line overrides; each one that is set goes into the config hash.
struct ScenarioOverrides {
  std::optional<std::string> controller;  ///< run only this controller
  std::optional<double> duration_s;
  std::optional<double> sample_period_s;
  std::optional<std::string> model_path;
};

/// w0 = gear_ratio * V_op(size, number) from the model file (Eq. 20).
double target_from_model(const std::filesystem::path& model_path, double size_mm, double number,
                         double gear_ratio, bool* inside_region = nullptr);

/// Reads, validates (reject_unknown_keys) and checks the reach of the target.
Scenario load_scenario(const std::filesystem::path& path, const ScenarioOverrides& overrides = {});

/// The setup of one run of the scenario with `kind`.
SimulationSetup setup_for(const Scenario& scenario, ControllerKind kind);

}  // namespace sagmill::control
