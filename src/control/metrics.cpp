#include "sagmill/control/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sagmill::control {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// First index i in [begin, end) after which every sample up to end stays within band;
// end when the last sample is outside.
std::size_t stays_inside_from(const TimeSeries& s, std::size_t begin, std::size_t end,
                              double band) {
  std::size_t from = begin;
  for (std::size_t i = begin; i < end; ++i) {
    if (std::abs(s.speed[i] - s.target[i]) > band) from = i + 1;
  }
  return from;
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

Metrics compute_metrics(const TimeSeries& s, const MetricsOptions& o) {
  Metrics m;
  const std::size_t n = s.size();
  if (n < 2) return m;
  const double t_end = s.t.back();
  const double w0 = s.target.front();
  const double start = s.speed.front();
  const double change = w0 - start;
  const double dir = change >= 0.0 ? 1.0 : -1.0;

  // The transient window ends at the disturbance.
  std::size_t end = n;
  if (o.disturbance_time_s >= 0.0) {
    end = static_cast<std::size_t>(std::lower_bound(s.t.begin(), s.t.end(), o.disturbance_time_s) -
                                   s.t.begin());
  }
  const double band = o.band_fraction * std::abs(w0);

  // Rise time 10 % -> 90 % of the change.
  m.rise_time_s = kNaN;
  if (std::abs(change) > band) {
    double t10 = kNaN, t90 = kNaN;
    for (std::size_t i = 0; i < end; ++i) {
      const double f = (s.speed[i] - start) / change;
      if (std::isnan(t10) && f >= 0.1) t10 = s.t[i];
      if (std::isnan(t90) && f >= 0.9) {
        t90 = s.t[i];
        break;
      }
    }
    m.rise_time_s = t90 - t10;
  }
  // Settling time and overshoot over the transient window.
  const std::size_t settled = stays_inside_from(s, 0, end, band);
  m.settling_time_s = settled < end ? s.t[settled] : kNaN;
  double beyond = 0.0;
  for (std::size_t i = 0; i < end; ++i)
    beyond = std::max(beyond, dir * (s.speed[i] - w0));
  m.overshoot_pct = std::abs(change) > 0.0 ? 100.0 * beyond / std::abs(change) : 0.0;

  // Steady window: the last steady_window_s of the run.
  const double t_steady = t_end - o.steady_window_s;
  double sum_e = 0.0, wmin = INFINITY, wmax = -INFINITY, imin = INFINITY, imax = -INFINITY;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.t[i] < t_steady) continue;
    sum_e += s.target[i] - s.speed[i];
    wmin = std::min(wmin, s.speed[i]);
    wmax = std::max(wmax, s.speed[i]);
    imin = std::min(imin, s.iq[i]);
    imax = std::max(imax, s.iq[i]);
    ++count;
  }
  m.steady_state_error = count ? sum_e / static_cast<double>(count) : kNaN;
  m.chattering_pp = count ? wmax - wmin : kNaN;
  m.iq_ripple_pp = count ? imax - imin : kNaN;

  // Integral criteria (trapezoid rule) over the whole run.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double dt = s.t[i + 1] - s.t[i];
    const double e0 = s.target[i] - s.speed[i], e1 = s.target[i + 1] - s.speed[i + 1];
    m.iae += 0.5 * dt * (std::abs(e0) + std::abs(e1));
    m.ise += 0.5 * dt * (e0 * e0 + e1 * e1);
    m.itae += 0.5 * dt * (s.t[i] * std::abs(e0) + s.t[i + 1] * std::abs(e1));
    m.control_effort += 0.5 * dt * (s.iq[i] * s.iq[i] + s.iq[i + 1] * s.iq[i + 1]);
  }
  for (double v : s.iq)
    m.peak_iq = std::max(m.peak_iq, std::abs(v));

  // Recovery after the disturbance.
  m.recovery_time_s = kNaN;
  m.disturbance_dip = kNaN;
  if (o.disturbance_time_s >= 0.0 && end < n) {
    const double rband = o.recovery_band_fraction * std::abs(w0);
    double dip = 0.0;
    for (std::size_t i = end; i < n; ++i)
      dip = std::max(dip, std::abs(s.speed[i] - s.target[i]));
    m.disturbance_dip = dip;
    const std::size_t back = stays_inside_from(s, end, n, rband);
    if (back < n) m.recovery_time_s = s.t[back] - o.disturbance_time_s;
    if (back == end) m.recovery_time_s = 0.0;
  }
  return m;
}

nlohmann::json metrics_json(const Metrics& m) {
  return {
      {"rise_time_s", number_or_null(m.rise_time_s)},
      {"settling_time_s", number_or_null(m.settling_time_s)},
      {"overshoot_pct", number_or_null(m.overshoot_pct)},
      {"steady_state_error_rad_s", number_or_null(m.steady_state_error)},
      {"chattering_pp_rad_s", number_or_null(m.chattering_pp)},
      {"iq_ripple_pp_a", number_or_null(m.iq_ripple_pp)},
      {"iae", number_or_null(m.iae)},
      {"ise", number_or_null(m.ise)},
      {"itae", number_or_null(m.itae)},
      {"control_effort_a2_s", number_or_null(m.control_effort)},
      {"peak_iq_a", number_or_null(m.peak_iq)},
      {"recovery_time_s", number_or_null(m.recovery_time_s)},
      {"disturbance_dip_rad_s", number_or_null(m.disturbance_dip)},
  };
}

}  // namespace sagmill::control
