#include "sagmill/control/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

MetricsAccumulator::MetricsAccumulator(const MetricsOptions& options, double end_time_s)
    : o_(options),
      t_end_(end_time_s),
      wmin_(INFINITY),
      wmax_(-INFINITY),
      imin_(INFINITY),
      imax_(-INFINITY) {}

void MetricsAccumulator::add(double t, double speed, double target, double iq) {
  if (n_ == 0) {
    w0_ = target;
    start_ = speed;
    change_ = w0_ - start_;
    dir_ = change_ >= 0.0 ? 1.0 : -1.0;
    band_ = o_.band_fraction * std::abs(w0_);
    rband_ = o_.recovery_band_fraction * std::abs(w0_);
    rising_ = std::abs(change_) > band_;
  }
  const double e = target - speed;
  // The transient window ends at the disturbance (the first sample at or after it).
  const bool transient = !(o_.disturbance_time_s >= 0.0) || t < o_.disturbance_time_s;
  if (transient) {
    if (rising_ && !have90_) {
      const double f = (speed - start_) / change_;
      if (!have10_ && f >= 0.1) {
        t10_ = t;
        have10_ = true;
      }
      if (f >= 0.9) {
        t90_ = t;
        have90_ = true;
      }
    }
    if (std::abs(speed - target) > band_) {
      settle_pending_ = true;
    } else if (settle_pending_) {
      settled_t_ = t;
      settle_pending_ = false;
    }
    beyond_ = std::max(beyond_, dir_ * (speed - w0_));
  } else {
    const double d = std::abs(speed - target);
    dip_ = std::max(dip_, d);
    if (d > rband_) {
      back_pending_ = true;
    } else if (back_pending_) {
      back_t_ = t;
      back_index_ = post_;
      back_pending_ = false;
    }
    ++post_;
  }
  if (t >= t_end_ - o_.steady_window_s) {
    sum_e_ += e;
    wmin_ = std::min(wmin_, speed);
    wmax_ = std::max(wmax_, speed);
    imin_ = std::min(imin_, iq);
    imax_ = std::max(imax_, iq);
    ++count_;
  }
  if (n_ > 0) {
    const double dt = t - prev_t_;
    iae_ += 0.5 * dt * (std::abs(prev_e_) + std::abs(e));
    ise_ += 0.5 * dt * (prev_e_ * prev_e_ + e * e);
    itae_ += 0.5 * dt * (prev_t_ * std::abs(prev_e_) + t * std::abs(e));
    effort_ += 0.5 * dt * (prev_iq_ * prev_iq_ + iq * iq);
  }
  peak_iq_ = std::max(peak_iq_, std::abs(iq));
  prev_t_ = t;
  prev_e_ = e;
  prev_iq_ = iq;
  ++n_;
}

// A checkpoint's copy of the accumulator: plain numbers, so its bytes are its state.
static_assert(std::is_trivially_copyable<MetricsAccumulator>::value,
              "MetricsAccumulator's state is written as its bytes");

std::string MetricsAccumulator::state_bytes() const {
  return std::string(reinterpret_cast<const char*>(this), sizeof(*this));
}

void MetricsAccumulator::set_state_bytes(const std::string& bytes) {
  if (bytes.size() != sizeof(*this)) {
    throw InputError("checkpoint: the metrics state has " + std::to_string(bytes.size()) +
                     " bytes, this build's has " + std::to_string(sizeof(*this)));
  }
  std::memcpy(static_cast<void*>(this), bytes.data(), sizeof(*this));
}

Metrics MetricsAccumulator::result() const {
  Metrics m;
  if (n_ < 2) return m;
  m.rise_time_s = kNaN;
  if (rising_) m.rise_time_s = (have90_ ? t90_ : kNaN) - (have10_ ? t10_ : kNaN);
  m.settling_time_s = settle_pending_ ? kNaN : settled_t_;
  m.overshoot_pct = std::abs(change_) > 0.0 ? 100.0 * beyond_ / std::abs(change_) : 0.0;
  m.steady_state_error = count_ ? sum_e_ / static_cast<double>(count_) : kNaN;
  m.chattering_pp = count_ ? wmax_ - wmin_ : kNaN;
  m.iq_ripple_pp = count_ ? imax_ - imin_ : kNaN;
  m.iae = iae_;
  m.ise = ise_;
  m.itae = itae_;
  m.control_effort = effort_;
  m.peak_iq = peak_iq_;
  m.recovery_time_s = kNaN;
  m.disturbance_dip = kNaN;
  if (o_.disturbance_time_s >= 0.0 && post_ > 0) {
    m.disturbance_dip = dip_;
    if (!back_pending_) m.recovery_time_s = back_t_ - o_.disturbance_time_s;
    if (!back_pending_ && back_index_ == 0) m.recovery_time_s = 0.0;
  }
  return m;
}

Metrics compute_metrics(const TimeSeries& s, const MetricsOptions& o) {
  if (s.size() < 2) return Metrics{};
  MetricsAccumulator acc(o, s.t.back());
  for (std::size_t i = 0; i < s.size(); ++i)
    acc.add(s.t[i], s.speed[i], s.target[i], s.iq[i]);
  return acc.result();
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
