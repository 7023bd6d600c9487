#pragma once
// Load torque T_L at the motor shaft: constant, a step at a time (the paper's
// disturbance at 1 s), a ramp, or a piecewise-linear table against time or against
// mechanical motor speed (e.g. the mill torque from sag_dem, referred through the gear).
#include <string>
#include <vector>

namespace sagmill::control {

enum class LoadKind { kConstant, kStep, kRamp, kTableTime, kTableSpeed };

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

  LoadKind kind() const { return kind_; }
  /// T_L(t, w_m) in N m.
  double torque(double t, double omega_m) const;
  /// dT_L/dw_m (non-zero only for a speed table), for the Jacobian.
  double d_torque_d_speed(double t, double omega_m) const;
  /// Times where T_L(t) is not smooth; the integrator restarts there.
  std::vector<double> breakpoints() const;
  /// Largest |T_L| the load can take (for the reach check).
  double max_abs_torque() const;
  /// The step time for a step load (the disturbance instant); negative otherwise.
  double disturbance_time() const { return kind_ == LoadKind::kStep ? t0_ : -1.0; }

 private:
  LoadKind kind_ = LoadKind::kConstant;
  double a_ = 0.0, b_ = 0.0, t0_ = 0.0, t1_ = 0.0;
  std::vector<double> x_, y_;
};

}  // namespace sagmill::control
