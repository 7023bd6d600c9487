#pragma once
// Bounded search of the sliding mode gains (c, k, epsilon) with NLopt, minimising
//   J = ITAE + weight * chattering_pp   (+ a penalty when the run never settles),
// one closed-loop simulation per evaluation.
#include <string>
#include <vector>

#include "sagmill/control/metrics.hpp"
#include "sagmill/control/simulation.hpp"

namespace sagmill::control {

struct TuneOptions {
  SmcGains lower{1.0, 1.0, 0.01, 1.0};
  SmcGains upper{200.0, 200.0, 10.0, 1.0};
  double chattering_weight = 10.0;  ///< s rad/s per (rad/s) of chattering
  int max_evaluations = 80;
  std::string algorithm = "LN_BOBYQA";  ///< an NLopt local derivative-free algorithm name
};

struct TuneResult {
  SmcGains initial, best;
  Metrics before, after;
  double objective_before = 0.0, objective_after = 0.0;
  int evaluations = 0;
  std::string nlopt_result;
};

/// The NLopt algorithms tune accepts: derivative-free, with bound constraints (the
/// objective is a simulation and has no gradient).
const std::vector<std::string>& tune_algorithms();

/// Tunes setup.controller.smc starting from its current gains (clamped into bounds).
/// InputError for bad bounds or an algorithm not in tune_algorithms().
TuneResult tune_smc(const SimulationSetup& setup, const MetricsOptions& metrics,
                    const TuneOptions& options);

/// The objective for given gains (exposed for tests).
double tune_objective(const Metrics& m, const TuneOptions& options, double duration_s);

}  // namespace sagmill::control
