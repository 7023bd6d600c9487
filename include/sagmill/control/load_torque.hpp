#pragma once
// Load torque T_L at the motor shaft: constant, a step at a time (the paper's
// disturbance at 1 s), a ramp, a piecewise-linear table against time or against
// mechanical motor speed, or the mill's torque–speed curve from the DEM (a sweep's
// nz_curves.csv, dem_load.hpp) referred to the motor through the gear.
//
// Mill-side loads go through a Gear (ratio, efficiency): w_mill = w_m / n, and the torque
// is referred by the direction of the power flow (gear.hpp). A live DEM charge (the
// co-simulation: the charge's torque on the drum at each step) is another mill-side load
// of the same shape, T_mill(t, w_mill) through the same gear; it would be a kind beside
// kMillCurve.
#include <memory>
#include <string>
#include <vector>

#include "sagmill/control/gear.hpp"
#include "sagmill/control/torque_speed_curve.hpp"

namespace sagmill::control {

enum class LoadKind { kConstant, kStep, kRamp, kTableTime, kTableSpeed, kMillCurve };

class LoadTorque {
 public:
  static LoadTorque constant(double torque_n_m);
  /// T_L = before for t < time_s, after for t >= time_s.
  static LoadTorque step(double before_n_m, double after_n_m, double time_s);
  /// T_L = from before start, to after end, linear between.
  static LoadTorque ramp(double from_n_m, double to_n_m, double start_s, double end_s);
  /// Piecewise linear in x (time in s, or mechanical motor speed in rad/s), held
  /// constant outside the table. x must be strictly increasing; InputError otherwise.
  static LoadTorque table(LoadKind kind, std::vector<double> x, std::vector<double> torque_n_m,
                          const std::string& source);
  /// The mill's torque T_mill(w_mill) + k_sigma sigma(w_mill) of `curve` (N m against rad/s
  /// at the mill), referred to the motor through `gear`; from `step_time_s` on (when >= 0)
  /// the mill's torque is × `step_scale` (a sudden change of charge, the disturbance).
  static LoadTorque mill_curve(std::shared_ptr<const TorqueSpeedCurve> curve, const Gear& gear,
                               double k_sigma, double step_scale = 1.0, double step_time_s = -1.0);

  LoadKind kind() const { return kind_; }
  /// T_L(t, w_m) in N m.
  double torque(double t, double omega_m) const;
  /// dT_L/dw_m (non-zero only for a speed table), for the Jacobian.
  double d_torque_d_speed(double t, double omega_m) const;
  /// Times where T_L(t) is not smooth; the integrator restarts there.
  std::vector<double> breakpoints() const;
  /// Largest |T_L| the load can take (for the reach check).
  double max_abs_torque() const;
  /// Largest |T_L| while the motor turns at mechanical speeds in [lo, hi] (speed-dependent
  /// loads; the others: max_abs_torque()), and the speed where it is (`at_rad_s`, NaN for
  /// a load that does not depend on the speed).
  /// `with_step = false`: a mill curve without its step (the nominal charge).
  double peak_torque(double lo_rad_s, double hi_rad_s, double* at_rad_s = nullptr,
                     bool with_step = true) const;
  /// kMillCurve: the curve, the gear and k (null / default otherwise).
  const std::shared_ptr<const TorqueSpeedCurve>& curve() const { return curve_; }
  const Gear& gear() const { return gear_; }
  double k_sigma() const { return k_sigma_; }
  /// The step time for a step load or a mill curve's step (the disturbance instant);
  /// negative otherwise.
  double disturbance_time() const {
    return kind_ == LoadKind::kStep || kind_ == LoadKind::kMillCurve ? t0_ : -1.0;
  }
  /// kMillCurve: the factor on the mill's torque from disturbance_time() on (1: no step).
  double step_scale() const { return kind_ == LoadKind::kMillCurve ? b_ : 1.0; }

 private:
  double mill_torque(double t, double omega_mill) const;  // kMillCurve, at the mill

  LoadKind kind_ = LoadKind::kConstant;
  double a_ = 0.0, b_ = 0.0, t0_ = 0.0, t1_ = 0.0;
  std::vector<double> x_, y_;
  std::shared_ptr<const TorqueSpeedCurve> curve_;
  Gear gear_;
  double k_sigma_ = 0.0;
};

}  // namespace sagmill::control
