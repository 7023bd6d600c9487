#pragma once
// The discrete dq current PI with decoupling and a circular voltage limit (private: shared
// by simulate() and cosimulate()).
#include <algorithm>
#include <cmath>

#include "sagmill/control/motor.hpp"

namespace sagmill::control::detail {

class CurrentController {
 public:
  CurrentController(const MotorParams& m, double bandwidth, double ts)
      : m_(m), kp_(m.inductance_h * bandwidth), ki_(m.resistance_ohm * bandwidth), ts_(ts) {}
  void update(double iq_ref, double id, double iq, double omega_m, double* vd, double* vq) {
    const double we = m_.pole_pairs * omega_m;
    const double ed = -id, eq = iq_ref - iq;
    const double ud = kp_ * ed + int_d_ - we * m_.inductance_h * iq;
    const double uq = kp_ * eq + int_q_ + we * (m_.inductance_h * id + m_.flux_wb);
    const double mag = std::hypot(ud, uq);
    if (mag > m_.voltage_limit_v) {
      const double f = m_.voltage_limit_v / mag;  // limited: integrators frozen (anti-windup)
      *vd = ud * f;
      *vq = uq * f;
    } else {
      int_d_ += ki_ * ts_ * ed;
      int_q_ += ki_ * ts_ * eq;
      *vd = ud;
      *vq = uq;
    }
  }
  void preset(double vq_integral) { int_q_ = vq_integral; }
  /// The two integrators (checkpoints).
  double integral_d() const { return int_d_; }
  double integral_q() const { return int_q_; }
  void set_integrals(double d, double q) {
    int_d_ = d;
    int_q_ = q;
  }

 private:
  MotorParams m_;
  double kp_, ki_, ts_;
  double int_d_ = 0.0, int_q_ = 0.0;
};

}  // namespace sagmill::control::detail
