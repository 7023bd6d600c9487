#pragma once
// Tangential sub-model: Mindlin's no-slip spring with history and a Coulomb limit, as in
// LIGGGHTS' tangential_model_history and LAMMPS' tangential mindlin.
#include <cmath>

#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

struct MindlinTangential {
  static constexpr const char* kName = "mindlin";

  /// G* from 1/G* = (2 - ν1)/G1 + (2 - ν2)/G2.
  static double effective_shear_modulus(double g1, double nu1, double g2, double nu2) {
    return 1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2);
  }
  /// S_t = 8 G* √(R* δ).
  static double stiffness(double g_star, double root) { return 8.0 * g_star * root; }

  /// Turns the stored spring into the current tangent plane (normal n) keeping its
  /// length, so that a rigid rotation of the contact does not load or unload it.
  static void rotate_into_plane(Vec3& spring, const Vec3& n) {
    const double len2 = norm2(spring);
    if (len2 == 0.0) return;
    spring -= dot(spring, n) * n;
    const double proj2 = norm2(spring);
    if (proj2 > 0.0) spring *= std::sqrt(len2 / proj2);
  }

  /// Advances the spring by v_t dt and returns the tangential force on the first body,
  /// F_t = -S_t ξ - γ_t v_t, capped at μ |F_n|. When capped (sliding), the spring is set
  /// back to the length that, with the dashpot, gives exactly the capped force (LAMMPS'
  /// convention). Capping the total, not the spring alone as LIGGGHTS does, keeps a fast
  /// slider from feeling a dashpot force far above Coulomb while its spring builds up.
  static Vec3 force(Vec3& spring, const Vec3& v_t, double dt, double k_t, double gamma_t, double mu,
                    double fn_abs) {
    spring += v_t * dt;
    const Vec3 damping = v_t * gamma_t;
    // -(S ξ + γ v_t) written as (-S) ξ - γ v_t: the same value, without three negations.
    Vec3 ft = spring * (-k_t) - damping;
    const double limit = mu * fn_abs;
    const double ft2 = norm2(ft);
    if (ft2 > limit * limit) {
      ft *= limit / std::sqrt(ft2);
      spring = -(ft + damping) * (1.0 / k_t);
    }
    return ft;
  }
};

}  // namespace sagmill::dem
