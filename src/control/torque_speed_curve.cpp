#include "sagmill/control/torque_speed_curve.hpp"

#include <algorithm>
#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

std::string to_string(CurveInterpolation kind) {
  return kind == CurveInterpolation::kLinear ? "linear" : "pchip";
}

namespace {

int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

// Fritsch–Carlson slopes: weighted harmonic means of the neighbouring chords inside (0 at
// a local extremum of the data), the shape-preserving three-point formula at the ends.
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    delta[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) {
    d[0] = d[1] = delta[0];
    return d;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (sign(delta[k - 1]) * sign(delta[k]) <= 0) continue;  // extremum or flat: 0
    const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
    d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
  }
  auto end = [](double h0, double h1, double d0, double d1) {
    double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (sign(s) != sign(d0)) {
      s = 0.0;
    } else if (sign(d0) != sign(d1) && std::abs(s) > 3.0 * std::abs(d0)) {
      s = 3.0 * d0;
    }
    return s;
  };
  d[0] = end(h[0], h[1], delta[0], delta[1]);
  d[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  return d;
}

// Index k of the interval [x_k, x_{k+1}] holding v (v strictly inside the table).
std::size_t interval(const std::vector<double>& x, double v) {
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  return static_cast<std::size_t>(it - x.begin()) - 1;
}

}  // namespace

TorqueSpeedCurve::TorqueSpeedCurve(std::vector<double> omega_rad_s, std::vector<double> torque_n_m,
                                   std::vector<double> torque_err_n_m, CurveInterpolation kind,
                                   std::string source)
    : x_(std::move(omega_rad_s)),
      y_(std::move(torque_n_m)),
      e_(std::move(torque_err_n_m)),
      kind_(kind),
      source_(std::move(source)) {
  if (x_.empty() || x_.size() != y_.size() || x_.size() != e_.size())
    throw InputError(source_ +
                     ": a torque-speed curve needs at least one point and as many "
                     "torques and errors as speeds");
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const std::string at = source_ + ": point " + std::to_string(i + 1) + " (speed " +
                           std::to_string(x_[i]) + " rad/s)";
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i]) || !std::isfinite(e_[i]))
      throw InputError(at + " is not finite");
    if (e_[i] < 0.0) throw InputError(at + ": its standard error is negative");
    if (i > 0 && !(x_[i] > x_[i - 1]))
      throw InputError(at + ": the speeds must be strictly increasing");
  }
  if (kind_ == CurveInterpolation::kPchip) {
    d_ = pchip_slopes(x_, y_);
  } else {
    d_.assign(x_.size(), 0.0);
    for (std::size_t k = 0; k + 1 < x_.size(); ++k)
      d_[k] = (y_[k + 1] - y_[k]) / (x_[k + 1] - x_[k]);
    if (x_.size() > 1) d_.back() = d_[x_.size() - 2];
  }
}

double TorqueSpeedCurve::evaluate(double v, double* slope) const {
  if (slope) *slope = 0.0;
  if (v <= x_.front()) return y_.front();
  if (v >= x_.back()) return y_.back();
  const std::size_t k = interval(x_, v);
  const double h = x_[k + 1] - x_[k];
  if (kind_ == CurveInterpolation::kLinear) {
    const double s = (y_[k + 1] - y_[k]) / h;
    if (slope) *slope = s;
    return y_[k] + s * (v - x_[k]);
  }
  const double t = (v - x_[k]) / h, t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
               h11 = t3 - t2;
  if (slope) {
    *slope = ((6 * t2 - 6 * t) * y_[k] + (3 * t2 - 4 * t + 1) * h * d_[k] +
              (-6 * t2 + 6 * t) * y_[k + 1] + (3 * t2 - 2 * t) * h * d_[k + 1]) /
             h;
  }
  return h00 * y_[k] + h10 * h * d_[k] + h01 * y_[k + 1] + h11 * h * d_[k + 1];
}

double TorqueSpeedCurve::err_at(double v, double* slope) const {
  if (slope) *slope = 0.0;
  if (v <= x_.front()) return e_.front();
  if (v >= x_.back()) return e_.back();
  const std::size_t k = interval(x_, v);
  const double s = (e_[k + 1] - e_[k]) / (x_[k + 1] - x_[k]);
  if (slope) *slope = s;
  return e_[k] + s * (v - x_[k]);
}

double TorqueSpeedCurve::torque(double omega_rad_s, double k_sigma) const {
  const double t = evaluate(omega_rad_s, nullptr);
  return k_sigma == 0.0 ? t : t + k_sigma * err_at(omega_rad_s, nullptr);
}

double TorqueSpeedCurve::slope(double omega_rad_s, double k_sigma) const {
  double s = 0.0, se = 0.0;
  evaluate(omega_rad_s, &s);
  if (k_sigma != 0.0) err_at(omega_rad_s, &se);
  return s + k_sigma * se;
}

double TorqueSpeedCurve::torque_err(double omega_rad_s) const {
  return err_at(omega_rad_s, nullptr);
}

double TorqueSpeedCurve::max_abs_torque(double lo, double hi, double k_sigma,
                                        double* at_rad_s) const {
  if (lo > hi) std::swap(lo, hi);
  double best = -1.0, where = lo;
  auto consider = [&](double w) {
    const double t = std::abs(torque(w, k_sigma));
    if (t > best) {
      best = t;
      where = w;
    }
  };
  consider(lo);
  consider(hi);
  // Inside an interval a cubic piece (and the band's sum of two monotone pieces) can peak
  // between the knots: the knots and a fine sampling of every interval that [lo, hi] meets.
  constexpr int kPerInterval = 64;
  for (std::size_t k = 0; k + 1 < x_.size(); ++k) {
    if (x_[k + 1] < lo || x_[k] > hi) continue;
    for (int j = 0; j <= kPerInterval; ++j) {
      const double w = x_[k] + (x_[k + 1] - x_[k]) * j / kPerInterval;
      if (w >= lo && w <= hi) consider(w);
    }
  }
  if (at_rad_s) *at_rad_s = where;
  return best;
}

}  // namespace sagmill::control
