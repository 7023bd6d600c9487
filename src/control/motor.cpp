#include "sagmill/control/motor.hpp"

#include <cmath>
#include <string>

#include "sagmill/control/load_torque.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::control {

namespace {
void require_positive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw InputError(std::string("motor.") + name + " = " + std::to_string(v) +
                     " is not allowed; it must be a finite number > 0");
  }
}
}  // namespace

void MotorParams::validate() const {
  if (pole_pairs < 1) {
    throw InputError("motor.pole_pairs = " + std::to_string(pole_pairs) +
                     " is not allowed; it must be an integer >= 1");
  }
  require_positive("flux_wb", flux_wb);
  require_positive("inductance_h", inductance_h);
  require_positive("resistance_ohm", resistance_ohm);
  require_positive("inertia_kg_m2", inertia_kg_m2);
  require_positive("current_limit_a", current_limit_a);
  require_positive("voltage_limit_v", voltage_limit_v);
  if (!(viscous_friction_n_m_s >= 0.0) || !std::isfinite(viscous_friction_n_m_s)) {
    throw InputError("motor.viscous_friction_n_m_s must be a finite number >= 0");
  }
  if (!(max_speed_rad_s >= 0.0) || !std::isfinite(max_speed_rad_s)) {
    throw InputError("motor.max_speed_rad_s must be a finite number >= 0 (0: no rating)");
  }
}

std::size_t state_size(CurrentMode mode) {
  return mode == CurrentMode::kIdeal ? 1 : 3;
}
std::size_t speed_index(CurrentMode mode) {
  return mode == CurrentMode::kIdeal ? 0 : 2;
}

void plant_derivative(const MotorParams& m, const PlantInput& in, const LoadTorque* load, double t,
                      const double* y, double* dydt) {
  const std::size_t iw = speed_index(in.mode);
  const double w = y[iw];
  const double tl = load ? load->torque(t, w) : 0.0;
  const double iq = in.mode == CurrentMode::kIdeal ? in.iq : y[1];
  dydt[iw] = (electromagnetic_torque(m, iq) - tl - m.viscous_friction_n_m_s * w) / m.inertia_kg_m2;
  if (in.mode == CurrentMode::kPiLoop) {
    const double id = y[0];
    const double we = m.pole_pairs * w;
    const double L = m.inductance_h;
    dydt[0] = (in.vd - m.resistance_ohm * id + we * L * iq) / L;
    dydt[1] = (in.vq - m.resistance_ohm * iq - we * L * id - we * m.flux_wb) / L;
  }
}

void plant_jacobian(const MotorParams& m, const PlantInput& in, const LoadTorque* load, double t,
                    const double* y, double* jac) {
  const std::size_t iw = speed_index(in.mode);
  const double w = y[iw];
  const double dtl = load ? load->d_torque_d_speed(t, w) : 0.0;
  const double J = m.inertia_kg_m2;
  if (in.mode == CurrentMode::kIdeal) {
    jac[0] = -(m.viscous_friction_n_m_s + dtl) / J;
    return;
  }
  const double id = y[0], iq = y[1];
  const double p = m.pole_pairs;
  const double L = m.inductance_h, R = m.resistance_ohm;
  // row 0: d(di_d/dt)
  jac[0] = -R / L;
  jac[1] = p * w;
  jac[2] = p * iq;
  // row 1: d(di_q/dt)
  jac[3] = -p * w;
  jac[4] = -R / L;
  jac[5] = -p * id - p * m.flux_wb / L;
  // row 2: d(dw_m/dt)
  jac[6] = 0.0;
  jac[7] = m.torque_constant() / J;
  jac[8] = -(m.viscous_friction_n_m_s + dtl) / J;
}

}  // namespace sagmill::control
