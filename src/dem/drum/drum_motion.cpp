#include "sagmill/dem/drum/drum_motion.hpp"

#include <algorithm>
#include <cmath>

#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem {

namespace {

// Antiderivative of the piecewise-linear ω with F(t_0) = 0.
double antiderivative(const std::vector<double>& t, const std::vector<double>& w,
                      const std::vector<double>& F, double x) {
  const std::size_t n = t.size();
  if (x <= t.front()) return w.front() * (x - t.front());
  if (x >= t.back()) return F.back() + w.back() * (x - t.back());
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin()) - 1;
  (void)n;
  const double s = (x - t[k]) / (t[k + 1] - t[k]);
  const double wx = w[k] + s * (w[k + 1] - w[k]);
  return F[k] + 0.5 * (x - t[k]) * (w[k] + wx);
}

}  // namespace

OmegaSchedule OmegaSchedule::constant(double omega_rad_s) {
  return piecewise_linear({0.0}, {omega_rad_s});
}

OmegaSchedule OmegaSchedule::ramp(double omega0_rad_s, double omega1_rad_s, double t0_s,
                                  double t1_s) {
  if (!(t1_s > t0_s)) {
    throw InputError("drum motion: a ramp needs ramp_end_s > ramp_start_s (got " +
                     std::to_string(t0_s) + " and " + std::to_string(t1_s) + ")");
  }
  return piecewise_linear({t0_s, t1_s}, {omega0_rad_s, omega1_rad_s});
}

OmegaSchedule OmegaSchedule::piecewise_linear(std::vector<double> t_s,
                                              std::vector<double> omega_rad_s) {
  if (t_s.empty() || t_s.size() != omega_rad_s.size()) {
    throw InputError("drum motion: a schedule needs as many times as speeds, at least one (got " +
                     std::to_string(t_s.size()) + " times and " +
                     std::to_string(omega_rad_s.size()) + " speeds)");
  }
  for (std::size_t k = 0; k < t_s.size(); ++k) {
    if (!std::isfinite(t_s[k]) || !std::isfinite(omega_rad_s[k])) {
      throw InputError("drum motion: schedule point " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && !(t_s[k] > t_s[k - 1])) {
      throw InputError("drum motion: schedule times must increase strictly (point " +
                       std::to_string(k) + ")");
    }
  }
  OmegaSchedule s;
  s.t_ = std::move(t_s);
  s.w_ = std::move(omega_rad_s);
  s.theta_.assign(s.t_.size(), 0.0);
  for (std::size_t k = 1; k < s.t_.size(); ++k) {
    s.theta_[k] = s.theta_[k - 1] + 0.5 * (s.t_[k] - s.t_[k - 1]) * (s.w_[k] + s.w_[k - 1]);
  }
  return s;
}

double OmegaSchedule::omega(double t) const {
  if (t <= t_.front()) return w_.front();
  if (t >= t_.back()) return w_.back();
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double s = (t - t_[k]) / (t_[k + 1] - t_[k]);
  return w_[k] + s * (w_[k + 1] - w_[k]);
}

double OmegaSchedule::angle(double t) const {
  return antiderivative(t_, w_, theta_, t) - antiderivative(t_, w_, theta_, 0.0);
}

double OmegaSchedule::max_abs_omega() const {
  double m = 0.0;
  for (double w : w_)
    m = std::max(m, std::abs(w));
  return m;
}

DrumMotion::DrumMotion() : mode_(Mode::driven), schedule_(OmegaSchedule::constant(0.0)) {}

DrumMotion::DrumMotion(OmegaSchedule schedule)
    : mode_(Mode::scheduled), schedule_(std::move(schedule)) {
  advance_to(0.0);
}

DrumMotion DrumMotion::from_config(const io::ConfigSection& motion) {
  const std::string mode =
      motion.get_string("mode", "constant", {"constant", "ramp", "schedule", "driven"});
  if (mode == "constant") {
    return DrumMotion(OmegaSchedule::constant(motion.get_double("omega_rad_s", 0.0)));
  }
  if (mode == "ramp") {
    const double w0 = motion.get_double("omega_start_rad_s", 0.0);
    const double w1 = motion.require_double("omega_rad_s");
    const double t0 = motion.get_double("ramp_start_s", 0.0, io::Range::non_negative());
    const double t1 = motion.require_double("ramp_end_s", io::Range::positive());
    if (!(t1 > t0)) {
      throw InputError(motion.where("ramp_end_s") + ": must be greater than ramp_start_s");
    }
    return DrumMotion(OmegaSchedule::ramp(w0, w1, t0, t1));
  }
  if (mode == "schedule") {
    auto t = motion.get_double_array("schedule_time_s", {});
    auto w = motion.get_double_array("schedule_omega_rad_s", {});
    if (t.empty() || t.size() != w.size()) {
      throw InputError(motion.where("schedule_time_s") +
                       ": schedule_time_s and schedule_omega_rad_s must be non-empty arrays of "
                       "the same length");
    }
    try {
      return DrumMotion(OmegaSchedule::piecewise_linear(std::move(t), std::move(w)));
    } catch (const InputError& e) {
      throw InputError(motion.where("schedule_time_s") + ": " + e.what());
    }
  }
  DrumMotion driven;
  driven.set_speed(motion.get_double("omega_rad_s", 0.0));
  return driven;
}

void DrumMotion::update_trig() {
  cos_ = std::cos(theta_);
  sin_ = std::sin(theta_);
}

void DrumMotion::advance_to(double t) {
  if (mode_ == Mode::scheduled) {
    t_ = t;
    theta_ = schedule_.angle(t);
    omega_ = schedule_.omega(t);
  } else {
    if (t < t_) {
      throw InputError("drum motion: time went backwards (" + std::to_string(t) + " s after " +
                       std::to_string(t_) + " s)");
    }
    theta_ += omega_ * (t - t_);
    t_ = t;
  }
  update_trig();
}

void DrumMotion::set_speed(double omega_rad_s) {
  if (!std::isfinite(omega_rad_s)) {
    throw InputError("drum motion: the speed must be finite, got " + std::to_string(omega_rad_s));
  }
  if (mode_ == Mode::scheduled) {  // from here on the drive's: time and angle stay
    mode_ = Mode::driven;
    schedule_ = OmegaSchedule::constant(0.0);
  }
  omega_ = omega_rad_s;
}

void DrumMotion::set_state(double t, double theta, double omega_rad_s) {
  t_ = t;
  theta_ = theta;
  omega_ = mode_ == Mode::driven ? omega_rad_s : schedule_.omega(t);
  update_trig();
}

}  // namespace sagmill::dem
