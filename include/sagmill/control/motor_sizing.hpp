#pragma once
// A surface PMSM sized for the mill's load (docs/control.md, "A motor sized for the mill").
// From the load torque at the motor shaft at the operating speed (the DEM's torque at the
// optimal speed, through the gear) and the inverter's voltage limit V (peak phase):
//
//   rated torque    T_r = torque_margin × max(T_load(w_op), T_start / overload), T_start the
//                   largest load between rest and w_op: the DEM's torque at the optimal speed
//                   with a margin, unless the start needs more than the overload gives (a
//                   mill's torque falls with speed above ~0.8 rad/s: the start can govern);
//                   rated speed w_r = w_op; P_r = T_r w_r
//   maximum speed   w_max = speed_margin × w_r
//   pole pairs      p = round(2π f_r / w_r) (at least 1): the rated electrical frequency
//                   near f_r (a 50 Hz machine)
//   flux            at w_max and the current limit the voltage must stay inside the limit
//                   with a headroom h for the current loop. Per unit of V and I_max, with
//                   the synchronous reactance x and the resistance r at w_max,
//                   |v| = √((e + r)² + x²) = 1 − h, so e = √((1 − h)² − x²) − r and
//                   psi = e V / (p w_max)
//   currents        K_t = 1.5 p psi (Eq. 18), I_r = T_r / K_t, I_max = overload × I_r
//                   (T_max = overload × T_r for the start and the load's peak below w_op)
//   impedances      Z_b = V / I_max, L = x Z_b / (p w_max), R = r Z_b
//   rotor inertia   a solid steel cylinder carrying T_r at the air-gap shear stress sigma:
//                   T_r = 2 sigma V_rotor, l = lambda · 2 r, so r = (T_r / (4 π lambda
//                   sigma))^(1/3) and J = ½ rho π r⁴ l (a figure to set the motor's share beside
//                   the mill's referred inertia, not a catalogue value)
//
// So T_max >= torque_margin × T_start: the result starts the mill from rest and holds w_op with
// the margin by construction (check_reachable still checks every run, like any motor's).
#include <string>

#include "sagmill/control/motor.hpp"

namespace sagmill::control {

struct SizingRule {
  double torque_margin = 1.25;  ///< T_r / T_load(w_op)
  double overload = 1.5;        ///< I_max / I_r = T_max / T_r
  double speed_margin = 1.1;    ///< w_max / w_op
  double rated_frequency_hz = 50.0;
  double reactance_pu = 0.3;              ///< x = w_e,max L I_max / V
  double resistance_pu = 0.01;            ///< r = R I_max / V
  double voltage_headroom = 0.05;         ///< h: |v| at w_max and I_max = (1 − h) V
  double shear_stress_pa = 30000.0;       ///< sigma, air-gap tangential stress at T_r
  double rotor_length_to_diameter = 1.0;  ///< lambda = l / (2 r)
  double rotor_density_kg_m3 = 7800.0;
  /// InputError naming `where` (e.g. "motor.sizing") for a value out of range or a
  /// reactance and resistance that leave no voltage for the back-EMF.
  void validate(const std::string& where) const;
};

struct SizedMotor {
  MotorParams motor;              ///< mechanical speed frame; inertia_kg_m2 = the rotor's alone
  double load_torque_n_m = 0.0;   ///< T_load(w_op) at the motor shaft, the input
  double start_torque_n_m = 0.0;  ///< T_start, the largest load from rest to w_op, the input
  bool start_governs = false;     ///< T_start / overload > T_load(w_op) set the rating
  double rated_torque_n_m = 0.0;
  double rated_speed_rad_s = 0.0;
  double rated_power_w = 0.0;
  double rated_current_a = 0.0;
  double max_torque_n_m = 0.0;  ///< K_t I_max
  double torque_constant_n_m_a = 0.0;
  double rated_frequency_hz = 0.0;  ///< p w_r / 2π
  double back_emf_at_max_speed_v = 0.0;
  double voltage_at_max_speed_v = 0.0;  ///< |v_dq| at w_max and I_max
  double voltage_at_rated_v = 0.0;      ///< |v_dq| at w_r and I_r
  double base_impedance_ohm = 0.0;
  double rotor_radius_m = 0.0, rotor_length_m = 0.0, rotor_inertia_kg_m2 = 0.0;
};

/// The motor of the rule for a load `load_torque_n_m` (> 0, motor shaft) at the operating
/// speed `operating_speed_rad_s` (> 0, mechanical), the largest load on the way up from rest
/// `start_torque_n_m` (>= 0), inverter limit `voltage_limit_v`.
SizedMotor size_motor(const SizingRule& rule, double load_torque_n_m, double start_torque_n_m,
                      double operating_speed_rad_s, double voltage_limit_v);

}  // namespace sagmill::control
