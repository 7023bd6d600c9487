#pragma once
// A mill's torque against its speed, tabulated with a standard error at each speed (the
// DEM's batch-means error), interpolated between the tabulated speeds and held at the end
// values outside them.
//
//   linear: piecewise linear (continuous, kinks at the knots);
//   pchip:  the monotone piecewise cubic Hermite interpolant of Fritsch & Carlson (the
//           slopes of MATLAB's pchip and SciPy's PchipInterpolator): C¹, through every
//           point, monotone wherever the data are, no overshoot at a local extremum of
//           the data (its slope is 0 there). C¹ keeps the plant's Jacobian continuous
//           across the knots, which CVODE likes.
//
// The standard error is always interpolated linearly between the knots: the band
// T ± k σ then never pinches between two measured speeds (the error of an interpolated
// mean of two independent points, √((1−f)²σ0² + f²σ1²), is smaller; the linear
// value bounds it from above). torque(w, k) is the curve shifted by k standard errors,
// the way a scenario runs the load at mean ± k σ.
#include <cstddef>
#include <string>
#include <vector>

namespace sagmill::control {

enum class CurveInterpolation { kLinear, kPchip };
/// "linear", "pchip".
std::string to_string(CurveInterpolation kind);

class TorqueSpeedCurve {
 public:
  /// Speeds strictly increasing (rad/s), torques (N m) and standard errors (N m, >= 0),
  /// all finite, at least one point; InputError naming `source` otherwise.
  TorqueSpeedCurve(std::vector<double> omega_rad_s, std::vector<double> torque_n_m,
                   std::vector<double> torque_err_n_m, CurveInterpolation kind, std::string source);

  /// T(w) + k sigma(w) (N m); the end values outside [min_speed, max_speed].
  double torque(double omega_rad_s, double k_sigma = 0.0) const;
  /// dT/dw of torque(w, k) (N m s); 0 outside the table.
  double slope(double omega_rad_s, double k_sigma = 0.0) const;
  /// sigma(w), linear between the knots.
  double torque_err(double omega_rad_s) const;

  double min_speed() const { return x_.front(); }
  double max_speed() const { return x_.back(); }
  bool inside(double omega_rad_s) const {
    return omega_rad_s >= x_.front() && omega_rad_s <= x_.back();
  }
  /// The largest |T + k sigma| over [lo, hi] (held outside the table) and where it is.
  double max_abs_torque(double lo_rad_s, double hi_rad_s, double k_sigma,
                        double* at_rad_s = nullptr) const;

  const std::vector<double>& speeds() const { return x_; }
  const std::vector<double>& torques() const { return y_; }
  const std::vector<double>& torque_errs() const { return e_; }
  /// The knot slopes of the Hermite form (pchip) or of the chords (linear: of the left one).
  const std::vector<double>& knot_slopes() const { return d_; }
  CurveInterpolation interpolation() const { return kind_; }
  const std::string& source() const { return source_; }

 private:
  double evaluate(double omega, double* slope) const;
  double err_at(double omega, double* slope) const;

  std::vector<double> x_, y_, e_, d_;
  CurveInterpolation kind_;
  std::string source_;
};

}  // namespace sagmill::control
