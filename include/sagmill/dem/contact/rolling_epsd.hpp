#pragma once
// Rolling sub-model: elastic–plastic spring–dashpot (EPSD, Ai et al. 2011, Powder
// Technol. 206:269, model type C; LIGGGHTS rolling_model_epsd).
#include <cmath>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

struct EpsdRolling {
  static constexpr const char* kName = "epsd";

  /// k_r = 2.25 k_n μ_r² R*² (k_n the normal secant stiffness).
  static double stiffness(double kn, double mu_r, double r_eff) {
    return 2.25 * kn * mu_r * mu_r * r_eff * r_eff;
  }

  /// Advances the spring torque by -k_r ω dt and returns the torque on the first body.
  /// The spring is capped at μ_r R* F_n (full mobilisation, no damping then); below the
  /// cap the dashpot -C_r ω with C_r = 2 η_r √(I_r k_r) is added.
  static Vec3 torque(Vec3& spring, const Vec3& omega_rolling, double dt, double k_r, double limit,
                     double eta_r, double i_roll) {
    spring -= omega_rolling * (k_r * dt);
    const double m2 = norm2(spring);
    if (m2 > limit * limit) {
      spring *= limit / std::sqrt(m2);
      return spring;
    }
    return spring - omega_rolling * (2.0 * eta_r * std::sqrt(i_roll * k_r));
  }
};

}  // namespace sagmill::dem
