#pragma once
// The gear between the motor and the mill (pinion and girth gear): ratio n = w_m / w_mill
// and efficiency eta. A torque at the mill is referred to the motor shaft by the direction
// the power flows:
//
//   driving     (T_mill w_mill >= 0, the motor feeds the mill):  T_m = T_mill / (n eta)
//   overhauling (T_mill w_mill <  0, the mill drives the motor): T_m = T_mill eta / n
//
// so that the gear always loses (1 - eta) of the power passing through it; with eta = 1
// the power is conserved, T_m w_m = T_mill w_mill. An inertia at the mill is J_mill / n²
// at the motor (kinetic energy conserved; the gear's loss is charged to the load torque
// only, not to the acceleration torque: docs/control.md).
#include <string>

namespace sagmill::control {

struct Gear {
  double ratio = 1.0;       ///< n = w_motor / w_mill
  double efficiency = 1.0;  ///< eta in (0, 1]

  double mill_speed(double omega_motor_rad_s) const { return omega_motor_rad_s / ratio; }
  double motor_speed(double omega_mill_rad_s) const { return omega_mill_rad_s * ratio; }
  /// The motor-side torque of `torque_mill_n_m` at mill speed `omega_mill_rad_s`.
  double motor_torque(double torque_mill_n_m, double omega_mill_rad_s) const;
  /// The factor T_m / T_mill of the branch that holds at (torque, speed).
  double torque_factor(double torque_mill_n_m, double omega_mill_rad_s) const;
  /// J_mill / n².
  double motor_inertia(double inertia_mill_kg_m2) const {
    return inertia_mill_kg_m2 / (ratio * ratio);
  }
  /// InputError naming `where` (e.g. "target.gear_ratio") unless n > 0 and 0 < eta <= 1.
  void validate(const std::string& where) const;
};

}  // namespace sagmill::control
