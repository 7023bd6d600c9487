#pragma once
// Rolling sub-model: constant directional torque (CDT, LIGGGHTS rolling_model_cdt).
#include "sagmill/dem/contact/lane_ops.hpp"

namespace sagmill::dem {

struct ConstantTorqueRolling {
  static constexpr const char* kName = "cdt";

  /// Torque on the first body, -μ_r R* F_n ω̂ where ω is the relative angular velocity
  /// with its twisting (normal) part removed. Zero at zero rolling speed; it chatters
  /// about zero once rolling stops, which EPSD does not.
  template <class T>
  static LaneVec<T> torque(const LaneVec<T>& omega_rolling, T mu_r, T r_eff, T fn_elastic) {
    using L = Lanes<T>;
    const T w2 = norm2(omega_rolling);
    const LaneVec<T> t = omega_rolling * (-mu_r * r_eff * fn_elastic / L::sqrt(w2));
    const auto at_rest = w2 == T{};
    return L::any(at_rest) ? L::select(at_rest, LaneVec<T>{}, t) : t;
  }
};

}  // namespace sagmill::dem
