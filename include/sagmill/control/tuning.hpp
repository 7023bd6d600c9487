#pragma once
// Bounded search of a speed controller's gains with NLopt, minimising
//   J = ITAE + weight * chattering_pp   (+ a penalty when the run never settles),
// one closed-loop simulation per evaluation: the sliding mode gains (c, k, epsilon) of the
// reaching laws, or the PI loop's (kp, ki), each searched in log space.
#include <string>
#include <vector>

#include "sagmill/control/metrics.hpp"
#include "sagmill/control/simulation.hpp"

namespace sagmill::control {

struct TuneOptions {
  SmcGains lower{1.0, 1.0, 0.01, 1.0};
  SmcGains upper{200.0, 200.0, 10.0, 1.0};
  /// PI bounds; a bound of 0 is the start's gain / pi_span (lower) or × pi_span (upper).
  PiGains pi_lower{0.0, 0.0};
  PiGains pi_upper{0.0, 0.0};
  double pi_span = 100.0;
  double chattering_weight = 10.0;  ///< s rad/s per (rad/s) of chattering
  int max_evaluations = 80;
  std::string algorithm = "LN_BOBYQA";  ///< an NLopt local derivative-free algorithm name
};

struct TuneResult {
  ControllerKind kind = ControllerKind::kImproved;
  SmcGains initial, best;       ///< sliding mode (the start's for a PI run)
  PiGains pi_initial, pi_best;  ///< PI (the start's for a sliding mode run)
  PiGains pi_lower, pi_upper;   ///< the PI bounds used
  Metrics before, after;
  double objective_before = 0.0, objective_after = 0.0;
  int evaluations = 0;
  std::string nlopt_result;
};

/// The NLopt algorithms tune accepts: derivative-free, with bound constraints (the
/// objective is a simulation and has no gradient).
const std::vector<std::string>& tune_algorithms();

/// Tunes setup.controller.smc starting from its current gains (clamped into bounds).
/// InputError for bad bounds, a PI controller or an algorithm not in tune_algorithms().
TuneResult tune_smc(const SimulationSetup& setup, const MetricsOptions& metrics,
                    const TuneOptions& options);

/// Tunes the gains of setup.controller.kind: tune_smc for a reaching law, (kp, ki) for PI
/// (ki > 0 at the start: a log-space search cannot leave 0).
TuneResult tune_controller(const SimulationSetup& setup, const MetricsOptions& metrics,
                           const TuneOptions& options);

/// The objective for given gains (exposed for tests).
double tune_objective(const Metrics& m, const TuneOptions& options, double duration_s);

}  // namespace sagmill::control
