#include "sagmill/control/gear.hpp"

#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::control {

double Gear::torque_factor(double torque_mill_n_m, double omega_mill_rad_s) const {
  // At rest (w = 0) the motor holds the load: the driving branch.
  const bool driving = torque_mill_n_m * omega_mill_rad_s >= 0.0;
  return driving ? 1.0 / (ratio * efficiency) : efficiency / ratio;
}

double Gear::motor_torque(double torque_mill_n_m, double omega_mill_rad_s) const {
  return torque_mill_n_m * torque_factor(torque_mill_n_m, omega_mill_rad_s);
}

void Gear::validate(const std::string& where) const {
  if (!(ratio > 0.0) || !std::isfinite(ratio)) {
    throw InputError(where + ": the gear ratio " + std::to_string(ratio) +
                     " is not allowed; it must be a finite number > 0");
  }
  if (!(efficiency > 0.0 && efficiency <= 1.0)) {
    throw InputError(where + ": the gear efficiency " + std::to_string(efficiency) +
                     " is not allowed; it must lie in (0, 1]");
  }
}

}  // namespace sagmill::control
