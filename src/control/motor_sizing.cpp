#include "sagmill/control/motor_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void check(bool ok, const std::string& where, const char* key, double v, const char* allowed) {
  if (!ok || !std::isfinite(v)) {
    throw InputError(where + "." + key + " = " + num(v) + " is not allowed; it must be " + allowed);
  }
}

}  // namespace

void SizingRule::validate(const std::string& where) const {
  check(torque_margin >= 1.0, where, "torque_margin", torque_margin, ">= 1");
  check(overload >= 1.0, where, "overload", overload, ">= 1");
  check(speed_margin >= 1.0, where, "speed_margin", speed_margin, ">= 1");
  check(rated_frequency_hz > 0.0, where, "rated_frequency_hz", rated_frequency_hz, "> 0");
  check(reactance_pu > 0.0 && reactance_pu < 1.0, where, "reactance_pu", reactance_pu, "in (0, 1)");
  check(resistance_pu > 0.0 && resistance_pu < 1.0, where, "resistance_pu", resistance_pu,
        "in (0, 1)");
  check(voltage_headroom >= 0.0 && voltage_headroom < 1.0, where, "voltage_headroom",
        voltage_headroom, "in [0, 1)");
  check(shear_stress_pa > 0.0, where, "shear_stress_pa", shear_stress_pa, "> 0");
  check(rotor_length_to_diameter > 0.0, where, "rotor_length_to_diameter", rotor_length_to_diameter,
        "> 0");
  check(rotor_density_kg_m3 > 0.0, where, "rotor_density_kg_m3", rotor_density_kg_m3, "> 0");
  const double room = 1.0 - voltage_headroom;
  const double e = room > reactance_pu
                       ? std::sqrt(room * room - reactance_pu * reactance_pu) - resistance_pu
                       : -1.0;
  if (!(e > 0.0)) {
    throw InputError(where + ": reactance_pu = " + num(reactance_pu) + ", resistance_pu = " +
                     num(resistance_pu) + " and voltage_headroom = " + num(voltage_headroom) +
                     " leave no voltage for the back-EMF (√((1 − h)² − x²) − r = " + num(e) +
                     " <= 0)");
  }
}

SizedMotor size_motor(const SizingRule& rule, double load_torque_n_m, double start_torque_n_m,
                      double w_op, double voltage_limit_v) {
  rule.validate("motor.sizing");
  if (!(load_torque_n_m > 0.0) || !std::isfinite(load_torque_n_m)) {
    throw InputError("motor.sizing: the load torque at the operating speed is " +
                     num(load_torque_n_m) + " N m; sizing needs a load > 0");
  }
  if (!(start_torque_n_m >= 0.0) || !std::isfinite(start_torque_n_m)) {
    throw InputError("motor.sizing: the load's largest torque from rest is " +
                     num(start_torque_n_m) + " N m; it must be a finite number >= 0");
  }
  if (!(w_op > 0.0) || !std::isfinite(w_op))
    throw InputError("motor.sizing: the operating speed must be > 0 (got " + num(w_op) + ")");
  if (!(voltage_limit_v > 0.0) || !std::isfinite(voltage_limit_v))
    throw InputError("motor.sizing: motor.voltage_limit_v must be > 0");
  SizedMotor s;
  s.load_torque_n_m = load_torque_n_m;
  s.start_torque_n_m = start_torque_n_m;
  s.start_governs = start_torque_n_m / rule.overload > load_torque_n_m;
  s.rated_torque_n_m =
      rule.torque_margin * std::max(load_torque_n_m, start_torque_n_m / rule.overload);
  s.rated_speed_rad_s = w_op;
  s.rated_power_w = s.rated_torque_n_m * w_op;
  const double w_max = rule.speed_margin * w_op;
  const int p =
      std::max(1, static_cast<int>(std::lround(2.0 * M_PI * rule.rated_frequency_hz / w_op)));
  const double we_max = p * w_max;
  const double room = 1.0 - rule.voltage_headroom;
  const double e =
      std::sqrt(room * room - rule.reactance_pu * rule.reactance_pu) - rule.resistance_pu;
  const double psi = e * voltage_limit_v / we_max;
  const double kt = 1.5 * p * psi;
  s.torque_constant_n_m_a = kt;
  s.rated_current_a = s.rated_torque_n_m / kt;
  const double i_max = rule.overload * s.rated_current_a;
  s.max_torque_n_m = kt * i_max;
  s.base_impedance_ohm = voltage_limit_v / i_max;
  const double L = rule.reactance_pu * s.base_impedance_ohm / we_max;
  const double R = rule.resistance_pu * s.base_impedance_ohm;
  s.rated_frequency_hz = p * w_op / (2.0 * M_PI);
  s.back_emf_at_max_speed_v = we_max * psi;
  s.voltage_at_max_speed_v = std::hypot(R * i_max + we_max * psi, we_max * L * i_max);
  const double we_r = p * w_op;
  s.voltage_at_rated_v =
      std::hypot(R * s.rated_current_a + we_r * psi, we_r * L * s.rated_current_a);
  const double lambda = rule.rotor_length_to_diameter;
  s.rotor_radius_m = std::cbrt(s.rated_torque_n_m / (4.0 * M_PI * lambda * rule.shear_stress_pa));
  s.rotor_length_m = 2.0 * lambda * s.rotor_radius_m;
  const double r = s.rotor_radius_m;
  s.rotor_inertia_kg_m2 = 0.5 * rule.rotor_density_kg_m3 * M_PI * r * r * r * r * s.rotor_length_m;

  MotorParams& m = s.motor;
  m.pole_pairs = p;
  m.flux_wb = psi;
  m.inductance_h = L;
  m.resistance_ohm = R;
  m.inertia_kg_m2 = s.rotor_inertia_kg_m2;
  m.current_limit_a = i_max;
  m.voltage_limit_v = voltage_limit_v;
  m.max_speed_rad_s = w_max;
  m.frame = SpeedFrame::kMechanical;
  return s;
}

}  // namespace sagmill::control
