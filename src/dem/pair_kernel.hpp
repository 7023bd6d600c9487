#pragma once
// The sphere–sphere contact law of Simulation::pair_forces, evaluated for two contacts at
// once: lane 0 of every value belongs to one contact, lane 1 to the other.
//
// Why: the scalar law (evaluate_contact) keeps ~40 doubles live and the baseline x86-64
// target has 16 XMM registers, so a third of its instructions were spills, reloads and
// copies. With both contacts in one register each instruction does the work of two, and
// the pressure per contact halves. Every lane performs exactly the operations of
// evaluate_contact and its sub-models, in the same order (the branches become selects), so
// the results are bit-identical to the scalar law; keep the two in step when changing one.
// GCC/Clang vector extensions: SSE2 on x86-64 (baseline, no -march), plain scalar code
// where the target has no 2 x double vectors.
#include <cstdint>
#include <cstring>

#include "sagmill/dem/contact_model.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sagmill::dem::detail {

/// Touching pairs collected by the geometry pass before the force pass runs over them
/// (even, so that only a chunk's last batch can leave a lane empty).
constexpr std::uint32_t kTouchBlock = 32;

/// A listed pair that the geometry pass found touching: what the force pass needs of the
/// geometry. Plain doubles, not Vec3, so that the buffer stays uninitialised.
struct PairTouch {
  std::uint32_t slot;  ///< slot in the neighbour list
  std::uint32_t i;     ///< owner of the slot
  std::uint32_t j;     ///< partner
  double r;            ///< centre distance |d|
  double nx, ny, nz;   ///< unit normal from j toward i
};

using v2d = double __attribute__((vector_size(16)));
using v2m = long long __attribute__((vector_size(16)));  ///< lane masks of comparisons

inline v2d lanes(double a, double b) {
  return v2d{a, b};
}
inline v2d vsqrt(v2d a) {
#if defined(__SSE2__)
  return _mm_sqrt_pd(a);
#else
  return v2d{std::sqrt(a[0]), std::sqrt(a[1])};
#endif
}
/// |a| by clearing the sign bit, as std::fabs does (also for -0).
inline v2d vabs(v2d a) {
  constexpr long long kMagnitude = 0x7fffffffffffffffLL;
  return (v2d)((v2m)a & v2m{kMagnitude, kMagnitude});
}
/// a where the mask m (a lane comparison) is set, else b.
template <class Mask>
inline v2d select(Mask m, v2d a, v2d b) {
  return m ? a : b;
}

/// Vec3 with two lanes per component; the operations are those of vec3.hpp.
struct V3 {
  v2d x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(const V3& a, const V3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator-(const V3& a) {
  return {-a.x, -a.y, -a.z};
}
inline V3 operator*(const V3& a, v2d s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline v2d dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline v2d norm2(const V3& a) {
  return dot(a, a);
}
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// Whether a lane comparison holds in some lane / in both lanes. The law's rare cases
/// (sliding, an empty spring, no rolling) take a select only when some lane needs it.
template <class Mask>
inline bool any(Mask m) {
#if defined(__SSE2__)
  return _mm_movemask_pd((__m128d)m) != 0;
#else
  return m[0] != 0 || m[1] != 0;
#endif
}
template <class Mask>
inline bool all(Mask m) {
#if defined(__SSE2__)
  return _mm_movemask_pd((__m128d)m) == 3;
#else
  return m[0] != 0 && m[1] != 0;
#endif
}

template <class Mask>
inline V3 select(Mask m, const V3& a, const V3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
inline V3 lanes(const double* a, const double* b) {
  return {lanes(a[0], b[0]), lanes(a[1], b[1]), lanes(a[2], b[2])};
}
inline void store_lane(const V3& v, int lane, double* out) {
  out[0] = v.x[lane];
  out[1] = v.y[lane];
  out[2] = v.z[lane];
}
inline Vec3 lane(const V3& v, int k) {
  return {v.x[k], v.y[k], v.z[k]};
}

/// Per-pair constants of PairCoefficients, one contact per lane.
struct PairCoefficientLanes {
  v2d e_star, g_star, beta, tangent_damp_ratio, mu_s, mu_r, eta_r;
  PairCoefficientLanes(const PairCoefficients& a, const PairCoefficients& b)
      : e_star(lanes(a.e_star, b.e_star)),
        g_star(lanes(a.g_star, b.g_star)),
        beta(lanes(a.beta, b.beta)),
        tangent_damp_ratio(lanes(a.tangent_damp_ratio, b.tangent_damp_ratio)),
        mu_s(lanes(a.mu_s, b.mu_s)),
        mu_r(lanes(a.mu_r, b.mu_r)),
        eta_r(lanes(a.eta_r, b.eta_r)) {}
};

/// ContactKinematics, one contact per lane.
struct PairKinematicsLanes {
  V3 n, v_rel, arm_omega, omega_rel;
  v2d overlap, r_eff, m_eff, i_roll;
};

/// ContactForces, one contact per lane, plus what the caller records.
struct PairForceLanes {
  V3 force, tangential, rolling;
  v2d vn;  ///< normal approach speed (for the impact spectrum)
};

/// MindlinTangential::rotate_into_plane, per lane.
inline void rotate_into_plane(V3& spring, const V3& n) {
  const v2d zero{0.0, 0.0};
  const v2d len2 = norm2(spring);
  const V3 in_plane = spring - n * dot(spring, n);
  const v2d proj2 = norm2(in_plane);
  const V3 rotated = in_plane * vsqrt(len2 / proj2);
  if (all((len2 != zero) & (proj2 > zero))) {
    spring = rotated;
  } else {  // a new contact's empty spring stays as it is; one along n is only projected
    spring = select(len2 == zero, spring, select(proj2 > zero, rotated, in_plane));
  }
}

/// evaluate_contact<kRolling> for two contacts; `shear`, `roll` hold both lanes' springs
/// and are advanced (they stay as given in a lane whose pair has no tangential model).
template <RollingKind kRolling>
inline PairForceLanes evaluate_contact_lanes(const PairCoefficientLanes& c,
                                             const PairKinematicsLanes& k, double dt, V3& shear,
                                             V3& roll) {
  const v2d zero{0.0, 0.0};
  const v2d root = vsqrt(k.r_eff * k.overlap);                  // HertzNormal::root
  const v2d fn_el = (4.0 / 3.0) * c.e_star * root * k.overlap;  // HertzNormal::force
  const v2d vn = dot(k.v_rel, k.n);
  const v2d s_n = 2.0 * c.e_star * root;  // HertzNormal::tangent_stiffness
  const v2d gamma_n =
      -2.0 * std::sqrt(5.0 / 6.0) * c.beta * vsqrt(s_n * k.m_eff);  // RestitutionDamping
  const v2d fn = fn_el - gamma_n * vn;
  PairForceLanes out;
  out.vn = vn;
  out.force = k.n * fn;
  out.rolling = {zero, zero, zero};

  if constexpr (kRolling != RollingKind::none) {
    const V3 w = k.omega_rel - k.n * dot(k.omega_rel, k.n);
    if constexpr (kRolling == RollingKind::cdt) {  // ConstantTorqueRolling::torque
      const v2d w2 = norm2(w);
      const V3 torque = w * (-c.mu_r * k.r_eff * fn_el / vsqrt(w2));
      out.rolling = any(w2 == zero) ? select(w2 == zero, out.rolling, torque) : torque;
    } else {
      rotate_into_plane(roll, k.n);
      // EpsdRolling::stiffness of HertzNormal::secant_stiffness, then EpsdRolling::torque.
      const v2d kn = (4.0 / 3.0) * c.e_star * root;
      const v2d kr = 2.25 * kn * c.mu_r * c.mu_r * k.r_eff * k.r_eff;
      const v2d limit = c.mu_r * k.r_eff * fn_el;
      roll = roll - w * (kr * dt);
      const v2d m2 = norm2(roll);
      const auto capped = m2 > limit * limit;
      const V3 below_cap = roll - w * (2.0 * c.eta_r * vsqrt(k.i_roll * kr));
      if (any(capped)) {
        const V3 at_cap = roll * (limit / vsqrt(m2));
        roll = select(capped, at_cap, roll);
        out.rolling = select(capped, at_cap, below_cap);
      } else {
        out.rolling = below_cap;
      }
    }
  }

  // MindlinTangential (computed in both lanes, kept where μ_s > 0).
  const auto sliding_law = c.mu_s > zero;
  const V3 v_c = k.v_rel - cross(k.arm_omega, k.n);
  const V3 v_t = v_c - k.n * dot(v_c, k.n);
  V3 spring = shear;
  rotate_into_plane(spring, k.n);
  const v2d kt = 8.0 * c.g_star * root;
  const v2d gamma_t = gamma_n * c.tangent_damp_ratio;
  spring = spring + v_t * v2d{dt, dt};
  const V3 damping = v_t * gamma_t;
  V3 ft = spring * (-kt) - damping;
  const v2d limit = c.mu_s * vabs(fn);
  const v2d ft2 = norm2(ft);
  const auto capped = ft2 > limit * limit;
  if (any(capped)) {
    const V3 ft_capped = ft * (limit / vsqrt(ft2));
    ft = select(capped, ft_capped, ft);
    spring = select(capped, -(ft_capped + damping) * (1.0 / kt), spring);
  }
  if (all(sliding_law)) {
    out.tangential = ft;
    out.force = out.force + ft;
    shear = spring;
  } else {
    out.tangential = select(sliding_law, ft, V3{zero, zero, zero});
    out.force = select(sliding_law, out.force + ft, out.force);
    shear = select(sliding_law, spring, shear);
  }
  return out;
}

}  // namespace sagmill::dem::detail
