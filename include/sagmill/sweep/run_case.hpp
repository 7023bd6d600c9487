#pragma once
// One case of the sweep, measured by one of the strategies, all giving a CaseResult:
//
//  * grid   — the paper's protocol: an independent run per speed (fill, spin up, steady-state
//             test, average), every speed of the sweep's list.
//  * ladder — one run per case: fill and settle once at the lowest speed, then step up
//             through the speeds, warm-started, discarding a fixed transient at each.
//  * search — a ladder on a coarse subset of the speeds brackets the maximum; finer speeds
//             around it are then measured with longer averaging, and re-measured (their
//             estimates pooled) until the optimum's uncertainty meets the target or the
//             rounds run out.
//
// A case whose run fails (unstable, bad parameters) comes back with status failed and the
// reason; nothing is thrown for it. Only a stop request (the `stop` callback returns true
// between samples) throws CaseInterrupted, so that nothing half-done is recorded.
#include <functional>
#include <stdexcept>
#include <string>

#include "sagmill/sweep/case_result.hpp"
#include "sagmill/sweep/sweep_config.hpp"

namespace sagmill::sweep {

struct CaseInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Called between samples: the speed being measured and the simulated time of the case so
/// far. Returning true stops the case (CaseInterrupted).
using CaseMonitor = std::function<bool(double omega_rad_s, double dem_seconds)>;

CaseResult run_case(const SweepConfig& config, const Case& c, const CaseMonitor& monitor = {});

/// The speeds of `speeds` (sorted) nearest to an even spacing of `step` from the first one:
/// the coarse ladder of the search (always includes the first and last speed).
std::vector<double> coarse_speeds(const std::vector<double>& speeds, double step);

/// Two measurements of the same speed pooled as one longer average: means weighted by
/// their averaged time t, errors of independent windows combined,
/// σ = √(t₁² σ₁² + t₂² σ₂²) / (t₁ + t₂).
SpeedPoint pool(const SpeedPoint& a, const SpeedPoint& b);

}  // namespace sagmill::sweep
