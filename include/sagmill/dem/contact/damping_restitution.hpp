#pragma once
// Damping sub-model: the restitution-based viscous damping of EDEM and LIGGGHTS
// (Tsuji-type, proportional to δ^{1/4}). With no tensile cut-off it recovers the
// coefficient of restitution e exactly, for any impact speed, in a Hertz contact.
#include <cmath>

#include "sagmill/dem/contact/lane_ops.hpp"

namespace sagmill::dem {

struct RestitutionDamping {
  static constexpr const char* kName = "restitution";

  /// β = ln e / √(ln² e + π²), in (-1, 0]; 0 for e = 1 (elastic).
  static double beta(double restitution) {
    if (restitution >= 1.0) return 0.0;
    const double l = std::log(restitution);
    return l / std::sqrt(l * l + M_PI * M_PI);
  }
  /// γ = -2 √(5/6) β √(S m*) >= 0 for a contact of tangent stiffness S (S_n or S_t).
  template <class T>
  static T coefficient(T beta, T stiffness, T m_eff) {
    return -2.0 * std::sqrt(5.0 / 6.0) * beta * Lanes<T>::sqrt(stiffness * m_eff);
  }
};

}  // namespace sagmill::dem
