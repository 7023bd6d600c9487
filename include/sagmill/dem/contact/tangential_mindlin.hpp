#pragma once
// Tangential sub-model: Mindlin's no-slip spring with history and a Coulomb limit, as in
// LIGGGHTS' tangential_model_history and LAMMPS' tangential mindlin.
#include "sagmill/dem/contact/lane_ops.hpp"

namespace sagmill::dem {

struct MindlinTangential {
  static constexpr const char* kName = "mindlin";

  /// G* from 1/G* = (2 - ν1)/G1 + (2 - ν2)/G2.
  static double effective_shear_modulus(double g1, double nu1, double g2, double nu2) {
    return 1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2);
  }
  /// S_t = 8 G* √(R* δ).
  template <class T>
  static T stiffness(T g_star, T root) {
    return 8.0 * g_star * root;
  }

  /// Turns the stored spring into the current tangent plane (normal n) keeping its
  /// length, so that a rigid rotation of the contact does not load or unload it. A new
  /// contact's empty spring stays as it is; one along n is only projected.
  template <class V>
  static void rotate_into_plane(V& spring, const V& n) {
    using T = LaneOf<V>;
    using L = Lanes<T>;
    const T len2 = norm2(spring);
    const auto empty = len2 == T{};
    // For double this is the plain early return; without it the walls' loop took 4 % more
    // instructions (callgrind, drum).
    if (L::all(empty)) return;
    const V in_plane = spring - n * dot(spring, n);
    const T proj2 = norm2(in_plane);
    const auto in_plane_left = proj2 > T{};
    const V rotated = in_plane * L::sqrt(len2 / proj2);
    if (!L::any(empty) && L::all(in_plane_left)) {  // (one mask each: their & is slow)
      spring = rotated;
    } else {
      spring = L::select(empty, spring, L::select(in_plane_left, rotated, in_plane));
    }
  }

  /// Advances the spring by v_t dt and returns the tangential force on the first body,
  /// F_t = -S_t ξ - γ_t v_t, capped at μ |F_n|. When capped (sliding), the spring is set
  /// back to the length that, with the dashpot, gives exactly the capped force (LAMMPS'
  /// convention). Capping the total, not the spring alone as LIGGGHTS does, keeps a fast
  /// slider from feeling a dashpot force far above Coulomb while its spring builds up.
  template <class T>
  static LaneVec<T> force(LaneVec<T>& spring, const LaneVec<T>& v_t, T dt, T k_t, T gamma_t, T mu,
                          T fn_abs) {
    using L = Lanes<T>;
    spring = spring + v_t * dt;
    const LaneVec<T> damping = v_t * gamma_t;
    // -(S ξ + γ v_t) written as (-S) ξ - γ v_t: the same value, without three negations.
    LaneVec<T> ft = spring * (-k_t) - damping;
    const T limit = mu * fn_abs;
    const T ft2 = norm2(ft);
    const auto capped = ft2 > limit * limit;
    if (L::any(capped)) {
      const LaneVec<T> at_cap = ft * (limit / L::sqrt(ft2));
      ft = L::select(capped, at_cap, ft);
      spring = L::select(capped, -(at_cap + damping) * (1.0 / k_t), spring);
    }
    return ft;
  }
};

}  // namespace sagmill::dem
