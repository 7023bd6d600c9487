#pragma once
// Rolling sub-model: constant directional torque (CDT, LIGGGHTS rolling_model_cdt).
#include <cmath>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

struct ConstantTorqueRolling {
  static constexpr const char* kName = "cdt";

  /// Torque on the first body, -μ_r R* F_n ω̂ where ω is the relative angular velocity
  /// with its twisting (normal) part removed. Zero at zero rolling speed; it chatters
  /// about zero once rolling stops, which EPSD does not.
  static Vec3 torque(const Vec3& omega_rolling, double mu_r, double r_eff, double fn_elastic) {
    const double w2 = norm2(omega_rolling);
    if (w2 == 0.0) return {};
    return omega_rolling * (-mu_r * r_eff * fn_elastic / std::sqrt(w2));
  }
};

}  // namespace sagmill::dem
