#pragma once
// Surface-mounted permanent-magnet synchronous motor (SPMSM) in the rotor dq frame,
// the paper's Eqs. (14)-(19) with L_d = L_q = L:
//
//   L di_d/dt = v_d - R i_d + p w_m L i_q
//   L di_q/dt = v_q - R i_q - p w_m L i_d - p w_m psi
//   J dw_m/dt = T_e - T_L(t, w_m) - B w_m,      T_e = 1.5 p psi i_q      (Eq. 18)
//
// p is the number of POLE PAIRS (the paper's "P"; with P = poles Eq. 16 would read
// 3/4 P). w_m is the mechanical shaft speed; the electrical speed is w_e = p w_m.
// Eq. (17) (J/P) dw/dt = T_e - T_L is the same equation written for w = w_e.
//
// The speed controller sees a "controlled speed" w = kappa w_m, with kappa = 1
// (mechanical frame) or kappa = p (electrical frame, the paper's Eq. 17). Its model
// gain is M = kappa 1.5 p psi / J: for kappa = p this is the paper's M = 3 P^2 phi/(2J)
// of Eq. (22).
//
// State vector: ideal-current mode {w_m}; current-loop mode {i_d, i_q, w_m}.
#include <cstddef>

namespace sagmill::control {

class LoadTorque;

enum class SpeedFrame { kMechanical, kElectrical };
enum class CurrentMode { kIdeal, kPiLoop };

struct MotorParams {
  int pole_pairs = 4;                   ///< p
  double flux_wb = 0.2;                 ///< permanent-magnet flux linkage psi
  double inductance_h = 1e-3;           ///< L = L_d = L_q
  double resistance_ohm = 0.5;          ///< stator resistance R_s
  double inertia_kg_m2 = 0.01;          ///< J (motor + load referred to the motor shaft)
  double viscous_friction_n_m_s = 0.0;  ///< B
  double current_limit_a = 20.0;        ///< |i_q*| limit (and |i| limit of the current loop)
  double voltage_limit_v = 100.0;       ///< |v_dq| limit of the inverter
  double max_speed_rad_s = 0.0;         ///< mechanical speed rating; 0 = no rating
  SpeedFrame frame = SpeedFrame::kElectrical;

  /// K_t = 1.5 p psi (N m/A), Eq. (18).
  double torque_constant() const { return 1.5 * pole_pairs * flux_wb; }
  /// kappa: controlled speed = kappa * mechanical speed.
  double frame_factor() const { return frame == SpeedFrame::kElectrical ? pole_pairs : 1.0; }
  /// M = kappa K_t / J, the gain from i_q to the controlled acceleration (Eq. 22).
  double model_gain() const { return frame_factor() * torque_constant() / inertia_kg_m2; }
  /// Throws InputError naming the parameter when one is out of range.
  void validate() const;
};

/// What the plant is driven with between two controller samples (zero-order hold).
struct PlantInput {
  CurrentMode mode = CurrentMode::kIdeal;
  double iq = 0.0;  ///< ideal-current mode: i_q = i_q* (A)
  double vd = 0.0;  ///< current-loop mode: inverter voltages (V)
  double vq = 0.0;
};

/// Number of state variables for a mode (1 or 3).
std::size_t state_size(CurrentMode mode);
/// Index of w_m in the state vector.
std::size_t speed_index(CurrentMode mode);

/// dy/dt of the plant at time t (the equations above). `load` may be null (T_L = 0).
void plant_derivative(const MotorParams& motor, const PlantInput& input, const LoadTorque* load,
                      double t, const double* y, double* dydt);

/// Analytic Jacobian d(dy/dt)/dy, row-major n x n into `jac`.
void plant_jacobian(const MotorParams& motor, const PlantInput& input, const LoadTorque* load,
                    double t, const double* y, double* jac);

/// Electromagnetic torque T_e = 1.5 p psi i_q (Eq. 18).
inline double electromagnetic_torque(const MotorParams& motor, double iq) {
  return motor.torque_constant() * iq;
}

}  // namespace sagmill::control
