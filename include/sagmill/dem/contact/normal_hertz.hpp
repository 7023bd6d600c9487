#pragma once
// Normal sub-model: Hertz's elastic sphere contact. The per-contact kernels take any lane
// type T (lane_ops.hpp); the moduli and the energy are evaluated once per pair or per
// measurement, in double.
#include <cmath>

#include "sagmill/dem/contact/lane_ops.hpp"

namespace sagmill::dem {

struct HertzNormal {
  static constexpr const char* kName = "hertz";

  /// E* from 1/E* = (1 - ν1²)/E1 + (1 - ν2²)/E2.
  static double effective_modulus(double e1, double nu1, double e2, double nu2) {
    return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
  }
  /// √(R* δ): every Hertz–Mindlin stiffness is proportional to it, so it is computed once.
  template <class T>
  static T root(T r_eff, T overlap) {
    return Lanes<T>::sqrt(r_eff * overlap);
  }
  /// Elastic normal force magnitude k_n δ with k_n = 4/3 E* √(R* δ).
  template <class T>
  static T force(T e_star, T root, T overlap) {
    return (4.0 / 3.0) * e_star * root * overlap;
  }
  /// Secant stiffness k_n = 4/3 E* √(R* δ) (the one EPSD rolling scales with).
  template <class T>
  static T secant_stiffness(T e_star, T root) {
    return (4.0 / 3.0) * e_star * root;
  }
  /// Tangent stiffness S_n = dF/dδ = 2 E* √(R* δ) (the one the damping scales with).
  template <class T>
  static T tangent_stiffness(T e_star, T root) {
    return 2.0 * e_star * root;
  }
  /// Stored elastic energy (8/15) E* √R* δ^{5/2}.
  static double energy(double e_star, double r_eff, double overlap) {
    return (8.0 / 15.0) * e_star * std::sqrt(r_eff) * std::pow(overlap, 2.5);
  }
};

}  // namespace sagmill::dem
