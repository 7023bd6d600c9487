#pragma once
// Rolling sub-model: elastic–plastic spring–dashpot (EPSD, Ai et al. 2011, Powder
// Technol. 206:269, model type C; LIGGGHTS rolling_model_epsd).
#include "sagmill/dem/contact/lane_ops.hpp"

namespace sagmill::dem {

struct EpsdRolling {
  static constexpr const char* kName = "epsd";

  /// k_r = 2.25 k_n μ_r² R*² (k_n the normal secant stiffness).
  template <class T>
  static T stiffness(T kn, T mu_r, T r_eff) {
    return 2.25 * kn * mu_r * mu_r * r_eff * r_eff;
  }

  /// Advances the spring torque by -k_r ω dt and returns the torque on the first body.
  /// The spring is capped at μ_r R* F_n (full mobilisation, no damping then); below the
  /// cap the dashpot -C_r ω with C_r = 2 η_r √(I_r k_r) is added.
  template <class T>
  static LaneVec<T> torque(LaneVec<T>& spring, const LaneVec<T>& omega_rolling, T dt, T k_r,
                           T limit, T eta_r, T i_roll) {
    using L = Lanes<T>;
    spring = spring - omega_rolling * (k_r * dt);
    const T m2 = norm2(spring);
    const auto capped = m2 > limit * limit;
    const LaneVec<T> below_cap = spring - omega_rolling * (2.0 * eta_r * L::sqrt(i_roll * k_r));
    if (!L::any(capped)) return below_cap;
    const LaneVec<T> at_cap = spring * (limit / L::sqrt(m2));
    spring = L::select(capped, at_cap, spring);
    return L::select(capped, at_cap, below_cap);
  }
};

}  // namespace sagmill::dem
