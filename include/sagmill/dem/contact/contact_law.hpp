#pragma once
// The Hertz–Mindlin contact law, composed once from its sub-model kernels (normal, damping,
// tangential, rolling) for any lane type T (lane_ops.hpp): the walls evaluate it for one
// contact in double, the sphere pairs for two contacts at once (src/dem/engine/pair_kernel.hpp).
// Each lane does the operations of the double instantiation in the same order, so walls and
// pairs share the bits of one law (tests/dem/test_pair_kernel.cpp checks it).
#include <type_traits>

#include "sagmill/dem/contact/damping_restitution.hpp"
#include "sagmill/dem/contact/lane_ops.hpp"
#include "sagmill/dem/contact/normal_hertz.hpp"
#include "sagmill/dem/contact/rolling_cdt.hpp"
#include "sagmill/dem/contact/rolling_epsd.hpp"
#include "sagmill/dem/contact/tangential_mindlin.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

enum class RollingKind { none, cdt, epsd };

/// Constants of one material pair, precomputed at init.
struct PairCoefficients {
  double e_star = 0.0;              ///< effective Young's modulus E*
  double g_star = 0.0;              ///< effective shear modulus G*
  double beta = 0.0;                ///< ln e / √(ln² e + π²), 0 when damping is off
  double tangent_damp_ratio = 0.0;  ///< √(S_t / S_n) = √(4 G* / E*), so γ_t = γ_n · ratio
  double mu_s = 0.0;                ///< sliding friction, 0 when tangential is off
  double mu_r = 0.0;                ///< rolling friction
  double eta_r = 0.0;               ///< EPSD rolling damping ratio
};

/// One contact's kinematics, for the body "i" against body "j" (a sphere or a wall).
struct ContactKinematics {
  Vec3 n;                ///< unit normal from j toward i
  double overlap = 0.0;  ///< δ > 0
  Vec3 v_rel;            ///< v_i - v_j (centre velocities, or wall velocity at the point)
  Vec3 arm_omega;        ///< c_i ω_i + c_j ω_j (c: centre-to-contact-point distances)
  Vec3 omega_rel;        ///< ω_i - ω_j
  double r_eff = 0.0;    ///< R* (R_i for a wall)
  double m_eff = 0.0;    ///< m* (m_i for a wall)
  double i_roll = 0.0;   ///< EPSD rolling inertia (Ai et al.)
};

/// What the law returns for the contacts of one lane type.
template <class T>
struct ContactForcesOf {
  LaneVec<T> force;       ///< total force on i
  LaneVec<T> tangential;  ///< its tangential part (acts at the contact point)
  LaneVec<T> rolling;     ///< rolling-resistance torque on i (j gets the opposite)
  T vn{};                 ///< normal approach speed (v_i - v_j)·n
};
using ContactForces = ContactForcesOf<double>;

/// The pair constants as the law reads them, one getter each, from a `Gather` that maps a
/// member of PairCoefficients to its value in every lane. The two-lane gather reads both
/// table rows only where the law uses the value: gathered all at the start they would stay
/// live, and spilled, through the whole law.
template <class Gather>
struct CoefficientAccess {
  Gather gather;
  auto e_star() const { return gather(&PairCoefficients::e_star); }
  auto g_star() const { return gather(&PairCoefficients::g_star); }
  auto beta() const { return gather(&PairCoefficients::beta); }
  auto tangent_damp_ratio() const { return gather(&PairCoefficients::tangent_damp_ratio); }
  auto mu_s() const { return gather(&PairCoefficients::mu_s); }
  auto mu_r() const { return gather(&PairCoefficients::mu_r); }
  auto eta_r() const { return gather(&PairCoefficients::eta_r); }
};

/// The gather of one contact.
struct OnePair {
  const PairCoefficients& c;
  double operator()(double PairCoefficients::*m) const { return c.*m; }
};

/// One contact as the law reads it (the two-lane form, PairKinematicsLanes, gathers the
/// velocities from the bodies where they are used): kinematics and the stored springs
/// (3 doubles each; `roll` is read by EPSD only).
struct OneContact {
  using Lane = double;
  const ContactKinematics& k;
  const double* stored_shear;
  const double* stored_roll;
  const Vec3& n() const { return k.n; }
  double overlap() const { return k.overlap; }
  double r_eff() const { return k.r_eff; }
  double m_eff() const { return k.m_eff; }
  double i_roll() const { return k.i_roll; }
  const Vec3& v_rel() const { return k.v_rel; }
  const Vec3& arm_omega() const { return k.arm_omega; }
  const Vec3& omega_rel() const { return k.omega_rel; }
  Vec3 shear() const { return {stored_shear[0], stored_shear[1], stored_shear[2]}; }
  Vec3 roll() const { return {stored_roll[0], stored_roll[1], stored_roll[2]}; }
};

/// The law for the contacts `k` (`Contact::Lane` per value) with pair constants `c`: forces
/// and torque, and in `shear` and (EPSD) `roll` the stored springs `k.shear()`, `k.roll()`
/// advanced by dt (dt = 0 evaluates without advancing them, as for the forces at t = 0).
/// The stored springs are read where the law uses them, the advanced ones stored by the
/// caller (the pair pass: per lane, after the force sums).
template <RollingKind kRolling, class Coefficients, class Contact, class V>
[[gnu::always_inline]] inline ContactForcesOf<typename Contact::Lane> contact_law(
    const Coefficients& c, const Contact& k, double dt, V& shear, V& roll) {
  using T = typename Contact::Lane;
  using L = Lanes<T>;
  static_assert(std::is_same_v<V, LaneVec<T>>);
  const T root = HertzNormal::root(k.r_eff(), k.overlap());
  const T fn_el = HertzNormal::force(c.e_star(), root, k.overlap());
  const T vn = dot(k.v_rel(), k.n());
  const T gamma_n = RestitutionDamping::coefficient(
      c.beta(), HertzNormal::tangent_stiffness(c.e_star(), root), k.m_eff());
  // No tensile cut-off: the attractive tail near separation is what makes the recovered
  // restitution equal e exactly.
  const T fn = fn_el - gamma_n * vn;
  // Built from locals and returned at one point: a result assembled member by member along
  // several paths stayed in memory, and GCC then vectorised the walls' double instantiation
  // across x, y, z, which cost 6 % of wall_forces (measured with callgrind).
  V force = k.n() * fn;
  V tangential{};
  V rolling{};

  if constexpr (kRolling != RollingKind::epsd) (void)roll;
  if constexpr (kRolling != RollingKind::none) {
    const V omega_rel = k.omega_rel();
    const V w = omega_rel - k.n() * dot(omega_rel, k.n());
    if constexpr (kRolling == RollingKind::cdt) {
      rolling = ConstantTorqueRolling::torque(w, c.mu_r(), k.r_eff(), fn_el);
    } else {
      V spring = k.roll();
      MindlinTangential::rotate_into_plane(spring, k.n());
      const T kr = EpsdRolling::stiffness(HertzNormal::secant_stiffness(c.e_star(), root), c.mu_r(),
                                          k.r_eff());
      rolling = EpsdRolling::torque(spring, w, L::splat(dt), kr, c.mu_r() * k.r_eff() * fn_el,
                                    c.eta_r(), k.i_roll());
      roll = spring;
    }
  }

  // Only where μ_s > 0 (tangential model on); one branch for all lanes, as pairs without
  // friction are rare.
  const auto sliding_law = c.mu_s() > T{};
  if (L::any(sliding_law)) {
    const V v_c = k.v_rel() - cross(k.arm_omega(), k.n());
    const V v_t = v_c - k.n() * dot(v_c, k.n());
    const V stored = k.shear();
    V spring = stored;
    MindlinTangential::rotate_into_plane(spring, k.n());
    const T kt = MindlinTangential::stiffness(c.g_star(), root);
    const V ft = MindlinTangential::force(spring, v_t, L::splat(dt), kt,
                                          gamma_n * c.tangent_damp_ratio(), c.mu_s(), L::abs(fn));
    if (L::all(sliding_law)) {
      tangential = ft;
      force = force + ft;
      shear = spring;
    } else {
      tangential = L::select(sliding_law, ft, V{});
      force = L::select(sliding_law, force + ft, force);
      shear = L::select(sliding_law, spring, stored);
    }
  } else {
    shear = k.shear();
  }
  return {force, tangential, rolling, vn};
}

/// The law for one contact whose springs (3 doubles each; `roll` for EPSD only) are
/// advanced in place.
template <RollingKind kRolling>
inline ContactForces evaluate_contact(const PairCoefficients& c, const ContactKinematics& k,
                                      double dt, double* shear, double* roll) {
  Vec3 sh, rl;
  const ContactForces out = contact_law<kRolling>(CoefficientAccess<OnePair>{{c}},
                                                  OneContact{k, shear, roll}, dt, sh, rl);
  shear[0] = sh.x, shear[1] = sh.y, shear[2] = sh.z;
  if constexpr (kRolling == RollingKind::epsd) roll[0] = rl.x, roll[1] = rl.y, roll[2] = rl.z;
  return out;
}

}  // namespace sagmill::dem
