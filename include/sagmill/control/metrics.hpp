#pragma once
// Step-response metrics of a speed run, computed on the sampled series (trapezoid
// rule for integrals). Undefined values are NaN (JSON null).
#include <nlohmann/json.hpp>

#include "sagmill/control/simulation.hpp"

namespace sagmill::control {

struct MetricsOptions {
  double band_fraction = 0.02;            ///< settling band: |w - w0| <= band |w0|
  double steady_window_s = 0.2;           ///< last part of the run used as "steady state"
  double recovery_band_fraction = 0.002;  ///< band for the disturbance recovery
  double disturbance_time_s = -1.0;       ///< < 0: no disturbance
};

struct Metrics {
  double rise_time_s = 0.0;         ///< 10 % -> 90 % of the change (NaN without a change)
  double settling_time_s = 0.0;     ///< first time after which |e| stays inside the band
  double overshoot_pct = 0.0;       ///< beyond the target, % of |w0 - w(0)|
  double steady_state_error = 0.0;  ///< mean of w0 - w over the steady window
  double chattering_pp = 0.0;       ///< peak-to-peak speed over the steady window
  double iq_ripple_pp = 0.0;        ///< peak-to-peak i_q over the steady window
  double iae = 0.0, ise = 0.0, itae = 0.0;
  double control_effort = 0.0;   ///< integral of i_q^2 dt (A^2 s)
  double peak_iq = 0.0;          ///< max |i_q|
  double recovery_time_s = 0.0;  ///< after the disturbance (NaN without one)
  double disturbance_dip = 0.0;  ///< max |w - w0| after the disturbance
};

/// The settling window ends at the disturbance (when there is one) so the initial
/// transient and the recovery are measured separately.
Metrics compute_metrics(const TimeSeries& series, const MetricsOptions& options);

/// The metrics as JSON (units in the names, NaN as null).
nlohmann::json metrics_json(const Metrics& m);

}  // namespace sagmill::control
