#pragma once
// A scenario file (TOML, data/scenarios/*.toml): motor, current loop, controller
// gains, load, solver, metrics and the target speed w0 = n V_op(size, number)
// (Eq. 20) from a response-surface model file. See docs/control.md for every key.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sagmill/control/dem_load.hpp"
#include "sagmill/control/gear.hpp"
#include "sagmill/control/metrics.hpp"
#include "sagmill/control/mill_inertia.hpp"
#include "sagmill/control/motor_sizing.hpp"
#include "sagmill/control/simulation.hpp"

namespace sagmill::control {

struct TargetSpec {
  std::filesystem::path model_path;  ///< empty when the speed is given directly
  /// [target] optimal_speeds: V_op of the case from a sweep's optimal_speeds.csv (when set
  /// and no --model overrides it).
  std::filesystem::path optimal_speeds_path;
  double size_mm = 0.0;
  double number = 0.0;
  double gear_ratio = 1.0;
  double v_op_rad_s = 0.0;                   ///< mill speed from the model
  double target_speed_rad_s = 0.0;           ///< gear ratio x V_op
  std::optional<double> paper_target_rad_s;  ///< what the paper states, if anything
  std::optional<double> paper_v_op_rad_s;
  bool inside_design_region = true;
};

/// A [[run]]'s own gains (keys c, k, epsilon, boundary_layer; kp, ki), over the scenario's.
struct RunGains {
  ControllerKind kind = ControllerKind::kImproved;
  std::vector<std::pair<std::string, double>> smc_keys;
  std::vector<std::pair<std::string, double>> pi_keys;
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path source;
  SimulationSetup setup;  ///< setup.controller.kind is overwritten per run
  std::vector<ControllerKind> controllers;
  std::vector<RunGains> run_gains;  ///< one per controller, in the same order
  MetricsOptions metrics;
  TargetSpec target;
  std::string config_hash;  ///< content_hash of the file text + overrides
  Gear gear;                ///< [target] gear_ratio, gear_efficiency
  /// [load] type = "dem": the case's torque curve (also in setup.load).
  std::optional<DemTorqueCurve> dem_load;
  std::filesystem::path load_sweep_path;  ///< [load] sweep, when given (hash checked)
  /// [target] optimal_speeds: the sweep's optimum of the case.
  std::optional<DemOptimum> dem_optimum;
  /// [mill]: the mill's inertia, computed; setup.motor.inertia_kg_m2 = its motor_kg_m2.
  std::optional<MillInertia> inertia;
  std::filesystem::path mill_sweep_path;  ///< [mill] sweep
  /// [motor.sizing]: the motor of the rule (setup.motor is it, with the total inertia).
  std::optional<SizedMotor> sized_motor;
  std::optional<SizingRule> sizing_rule;
};

/// Command-line overrides; each one that is set goes into the config hash.
struct ScenarioOverrides {
  std::optional<std::string> controller;  ///< run only this controller
  std::optional<double> duration_s;
  std::optional<double> sample_period_s;
  std::optional<std::string> model_path;
  std::optional<double> band_fraction;  ///< metrics.band_fraction (the settling band)
};

/// w0 = gear_ratio * V_op(size, number) from the model file (Eq. 20).
double target_from_model(const std::filesystem::path& model_path, double size_mm, double number,
                         double gear_ratio, bool* inside_region = nullptr);

/// Reads, validates (reject_unknown_keys) and checks the reach of the target.
Scenario load_scenario(const std::filesystem::path& path, const ScenarioOverrides& overrides = {});

/// The setup of one run of the scenario with `kind`.
SimulationSetup setup_for(const Scenario& scenario, ControllerKind kind);

/// The scenario's reach check with another motor (the scenario's load, target and start):
/// "" when it can hold the load, else the InputError's message (torque needed against
/// torque available, or the voltage or speed it lacks).
std::string reach_verdict(const Scenario& scenario, const MotorParams& motor);

/// The largest load of the scenario's run on the way from its start to its target (motor
/// shaft, N m) and the mechanical speed where it is (NaN when the load does not depend on
/// the speed).
double scenario_peak_load(const Scenario& scenario, double* at_rad_s = nullptr);

}  // namespace sagmill::control
