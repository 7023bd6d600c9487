#include "sagmill/control/load_torque.hpp"

#include <algorithm>
#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

namespace {
void require_finite(const char* what, double v) {
  if (!std::isfinite(v)) throw InputError(std::string("load: ") + what + " must be finite");
}
}  // namespace

LoadTorque LoadTorque::constant(double torque_n_m) {
  require_finite("torque", torque_n_m);
  LoadTorque l;
  l.kind_ = LoadKind::kConstant;
  l.a_ = torque_n_m;
  return l;
}

LoadTorque LoadTorque::step(double before_n_m, double after_n_m, double time_s) {
  require_finite("torque before the step", before_n_m);
  require_finite("torque after the step", after_n_m);
  if (!(time_s >= 0.0) || !std::isfinite(time_s))
    throw InputError("load: the step time must be a finite number >= 0");
  LoadTorque l;
  l.kind_ = LoadKind::kStep;
  l.a_ = before_n_m;
  l.b_ = after_n_m;
  l.t0_ = time_s;
  return l;
}

LoadTorque LoadTorque::ramp(double from_n_m, double to_n_m, double start_s, double end_s) {
  require_finite("ramp start torque", from_n_m);
  require_finite("ramp end torque", to_n_m);
  if (!(start_s >= 0.0) || !(end_s > start_s) || !std::isfinite(end_s))
    throw InputError("load: the ramp needs 0 <= start_s < end_s (finite)");
  LoadTorque l;
  l.kind_ = LoadKind::kRamp;
  l.a_ = from_n_m;
  l.b_ = to_n_m;
  l.t0_ = start_s;
  l.t1_ = end_s;
  return l;
}

LoadTorque LoadTorque::table(LoadKind kind, std::vector<double> x, std::vector<double> torque_n_m,
                             const std::string& source) {
  if (kind != LoadKind::kTableTime && kind != LoadKind::kTableSpeed)
    throw InputError(source + ": a load table is against time or against speed");
  if (x.size() != torque_n_m.size() || x.empty())
    throw InputError(source + ": a load table needs at least one row and equal column lengths");
  if (x.size() > 1000000) throw InputError(source + ": a load table is limited to 10^6 rows");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(torque_n_m[i]))
      throw InputError(source + ": row " + std::to_string(i + 1) + " is not finite");
    if (i > 0 && !(x[i] > x[i - 1]))
      throw InputError(source + ": row " + std::to_string(i + 1) +
                       ": the abscissa must be strictly increasing");
  }
  if (kind == LoadKind::kTableTime && x.front() < 0.0)
    throw InputError(source + ": times in a load table must be >= 0");
  LoadTorque l;
  l.kind_ = kind;
  l.x_ = std::move(x);
  l.y_ = std::move(torque_n_m);
  return l;
}

LoadTorque LoadTorque::mill_curve(std::shared_ptr<const TorqueSpeedCurve> curve, const Gear& gear,
                                  double k_sigma, double step_scale, double step_time_s) {
  if (!curve) throw InputError("load: a mill curve needs a torque-speed curve");
  gear.validate("load");
  require_finite("k_sigma", k_sigma);
  if (!(step_scale >= 0.0) || !std::isfinite(step_scale))
    throw InputError("load: the step's scale of the mill torque must be a finite number >= 0");
  require_finite("step time", step_time_s);
  LoadTorque l;
  l.kind_ = LoadKind::kMillCurve;
  l.b_ = step_time_s >= 0.0 ? step_scale : 1.0;
  l.t0_ = step_time_s >= 0.0 ? step_time_s : -1.0;
  l.curve_ = std::move(curve);
  l.gear_ = gear;
  l.k_sigma_ = k_sigma;
  return l;
}

namespace {
// Piecewise-linear interpolation held constant outside; `slope` gets dy/dx.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double v,
                   double* slope) {
  if (slope) *slope = 0.0;
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double s = (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
  if (slope) *slope = s;
  return y[i - 1] + s * (v - x[i - 1]);
}
}  // namespace

double LoadTorque::torque(double t, double omega_m) const {
  switch (kind_) {
    case LoadKind::kConstant:
      return a_;
    case LoadKind::kStep:
      return t < t0_ ? a_ : b_;
    case LoadKind::kRamp: {
      const double f = std::clamp((t - t0_) / (t1_ - t0_), 0.0, 1.0);
      return a_ + f * (b_ - a_);
    }
    case LoadKind::kTableTime:
      return interpolate(x_, y_, t, nullptr);
    case LoadKind::kTableSpeed:
      return interpolate(x_, y_, omega_m, nullptr);
    case LoadKind::kMillCurve: {
      const double w = gear_.mill_speed(omega_m);
      return gear_.motor_torque(mill_torque(t, w), w);
    }
  }
  return 0.0;
}

double LoadTorque::mill_torque(double t, double omega_mill) const {
  const double scale = t0_ >= 0.0 && t >= t0_ ? b_ : 1.0;
  return scale * curve_->torque(omega_mill, k_sigma_);
}

double LoadTorque::d_torque_d_speed(double t, double omega_m) const {
  if (kind_ == LoadKind::kMillCurve) {
    // T_m = f T_mill(w_m / n): dT_m/dw_m = f T_mill'(w) / n (f constant on each branch).
    const double w = gear_.mill_speed(omega_m);
    const double scale = t0_ >= 0.0 && t >= t0_ ? b_ : 1.0;
    return gear_.torque_factor(mill_torque(t, w), w) * scale * curve_->slope(w, k_sigma_) /
           gear_.ratio;
  }
  if (kind_ != LoadKind::kTableSpeed) return 0.0;
  double slope = 0.0;
  interpolate(x_, y_, omega_m, &slope);
  return slope;
}

std::vector<double> LoadTorque::breakpoints() const {
  switch (kind_) {
    case LoadKind::kStep:
      return {t0_};
    case LoadKind::kRamp:
      return {t0_, t1_};
    case LoadKind::kTableTime:
      return x_;
    case LoadKind::kMillCurve:
      return t0_ >= 0.0 ? std::vector<double>{t0_} : std::vector<double>{};
    default:
      return {};
  }
}

double LoadTorque::max_abs_torque() const {
  switch (kind_) {
    case LoadKind::kConstant:
      return std::abs(a_);
    case LoadKind::kStep:
    case LoadKind::kRamp:
      return std::max(std::abs(a_), std::abs(b_));
    case LoadKind::kMillCurve: {
      const double lo = curve_->min_speed(), hi = curve_->max_speed();
      double at = lo;
      curve_->max_abs_torque(lo, hi, k_sigma_, &at);
      const double scale = std::max(1.0, b_);
      return std::abs(gear_.motor_torque(scale * curve_->torque(at, k_sigma_), at));
    }
    default: {
      double m = 0.0;
      for (double v : y_)
        m = std::max(m, std::abs(v));
      return m;
    }
  }
}

double LoadTorque::peak_torque(double lo, double hi, double* at_rad_s, bool with_step) const {
  if (lo > hi) std::swap(lo, hi);
  if (kind_ == LoadKind::kMillCurve) {
    double at = 0.0;
    curve_->max_abs_torque(gear_.mill_speed(lo), gear_.mill_speed(hi), k_sigma_, &at);
    if (at_rad_s) *at_rad_s = gear_.motor_speed(at);
    // The larger of the curve and the stepped curve (a step may raise or lower it).
    const double scale = with_step ? std::max(1.0, b_) : 1.0;
    return std::abs(gear_.motor_torque(scale * curve_->torque(at, k_sigma_), at));
  }
  if (kind_ == LoadKind::kTableSpeed) {
    // Piecewise linear: the largest |T| is at an end of [lo, hi] or at a knot inside it.
    double best = -1.0, where = lo;
    auto consider = [&](double w) {
      const double v = std::abs(interpolate(x_, y_, w, nullptr));
      if (v > best) {
        best = v;
        where = w;
      }
    };
    consider(lo);
    consider(hi);
    for (double x : x_)
      if (x > lo && x < hi) consider(x);
    if (at_rad_s) *at_rad_s = where;
    return best;
  }
  if (at_rad_s) *at_rad_s = std::nan("");
  return max_abs_torque();
}

}  // namespace sagmill::control
