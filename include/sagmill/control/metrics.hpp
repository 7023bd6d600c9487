#pragma once
// Step-response metrics of a speed run, computed on the sampled series (trapezoid
// rule for integrals). Undefined values are NaN (JSON null).
#include <string>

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

/// The metrics of a run fed one sample at a time, in time order, so that a run of any length
/// needs no stored series: `end_time_s` is the time of the last sample (the steady window is
/// the last steady_window_s before it). Gives the same numbers, bit for bit, as
/// compute_metrics of the whole series.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const MetricsOptions& options, double end_time_s);
  void add(double t, double speed, double target, double iq);
  Metrics result() const;
  /// Its complete state as bytes, and back (checkpoints; the same build reads them).
  std::string state_bytes() const;
  void set_state_bytes(const std::string& bytes);

 private:
  MetricsOptions o_;
  double t_end_;
  std::size_t n_ = 0;
  double w0_ = 0.0, start_ = 0.0, change_ = 0.0, dir_ = 1.0, band_ = 0.0, rband_ = 0.0;
  // Rise time.
  bool rising_ = false;
  double t10_ = 0.0, t90_ = 0.0;
  bool have10_ = false, have90_ = false;
  // Settling over the transient window: the time of the sample after the last one outside.
  double settled_t_ = 0.0;
  bool settle_pending_ = true;
  double beyond_ = 0.0;
  // Steady window.
  double sum_e_ = 0.0, wmin_, wmax_, imin_, imax_;
  std::size_t count_ = 0;
  // Integrals (trapezoid) need the previous sample.
  double prev_t_ = 0.0, prev_e_ = 0.0, prev_iq_ = 0.0;
  double iae_ = 0.0, ise_ = 0.0, itae_ = 0.0, effort_ = 0.0, peak_iq_ = 0.0;
  // Recovery after the disturbance.
  std::size_t post_ = 0;  ///< samples at or after the disturbance
  double dip_ = 0.0, back_t_ = 0.0;
  bool back_pending_ = true;
  std::size_t back_index_ = 0;  ///< index (among post samples) of the recovery candidate
};

/// The settling window ends at the disturbance (when there is one) so the initial
/// transient and the recovery are measured separately.
Metrics compute_metrics(const TimeSeries& series, const MetricsOptions& options);

/// The metrics as JSON (units in the names, NaN as null).
nlohmann::json metrics_json(const Metrics& m);

}  // namespace sagmill::control
