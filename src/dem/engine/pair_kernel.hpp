#pragma once
// The sphere–sphere contact law of Simulation::pair_forces, evaluated for two contacts at
// once: lane 0 of every value belongs to one contact, lane 1 to the other.
//
// Why: the scalar law (evaluate_contact) keeps ~40 doubles live and the baseline x86-64
// target has 16 XMM registers, so a third of its instructions were spills, reloads and
// copies. With both contacts in one register each instruction does the work of two, and the
// pressure per contact halves. Every lane performs exactly the operations of
// evaluate_contact and its sub-models, in the same order (the branches become selects), so
// the results are bit-identical to the scalar law; keep the two in step when changing one.
// GCC/Clang vector extensions: SSE2 on x86-64 (baseline, no -march), plain scalar code
// where the target has no 2 x double vectors.
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "sagmill/dem/contact/contact_model.hpp"
#include "sagmill/dem/engine/impact_event.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sagmill::dem::detail {

/// Touching pairs collected by the geometry pass before the force pass runs over them
/// (even, so that only a chunk's last batch can leave a lane empty).
constexpr std::uint32_t kTouchBlock = 64;

using v2d = double __attribute__((vector_size(16)));
using v2m = long long __attribute__((vector_size(16)));  ///< lane masks of comparisons

inline v2d lanes(double a, double b) {
  return v2d{a, b};
}

/// The touching pairs that the geometry pass found (slot order), as the force pass reads
/// them: structure of arrays, so that two consecutive pairs' values are one aligned 2-lane
/// load. The arrays stay uninitialised.
struct TouchList {
  using v2d_in_memory = double __attribute__((vector_size(16), aligned(16), may_alias));
  // One spare entry: an odd list is padded with a copy of its last pair (see pad).
  alignas(16) double r[kTouchBlock + 1];   ///< centre distance |d|
  alignas(16) double nx[kTouchBlock + 1];  ///< unit normal from j toward i
  alignas(16) double ny[kTouchBlock + 1];
  alignas(16) double nz[kTouchBlock + 1];
  std::uint32_t slot[kTouchBlock + 1];  ///< slot in the neighbour list
  std::uint32_t i[kTouchBlock + 1];     ///< owner of the slot
  std::uint32_t j[kTouchBlock + 1];     ///< partner
  std::uint32_t size = 0;

  bool full() const { return size == kTouchBlock; }
  void push(std::uint32_t s, std::uint32_t owner, std::uint32_t partner, double dist,
            const Vec3& n) {
    slot[size] = s, i[size] = owner, j[size] = partner;
    r[size] = dist, nx[size] = n.x, ny[size] = n.y, nz[size] = n.z;
    ++size;
  }
  /// Makes entry `size` a copy of the last one when the size is odd, so that the force pass
  /// may always compute two lanes (it stores only the real one).
  void pad() {
    if (size % 2 == 0) return;
    const std::uint32_t l = size - 1;
    slot[size] = slot[l], i[size] = i[l], j[size] = j[l];
    r[size] = r[l], nx[size] = nx[l], ny[size] = ny[l], nz[size] = nz[l];
  }
  /// Entries q and q + 1 (q even) of one of the double arrays.
  static v2d pair_at(const double* a, std::uint32_t q) {
    return *reinterpret_cast<const v2d_in_memory*>(a + q);
  }
};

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

/// Per-pair constants of PairCoefficients, one contact per lane, gathered where the law
/// uses them (not all at its start, where they would be live, and spilled, throughout).
struct PairCoefficientLanes {
  const PairCoefficients& a;
  const PairCoefficients& b;
  v2d e_star() const { return lanes(a.e_star, b.e_star); }
  v2d g_star() const { return lanes(a.g_star, b.g_star); }
  v2d beta() const { return lanes(a.beta, b.beta); }
  v2d tangent_damp_ratio() const { return lanes(a.tangent_damp_ratio, b.tangent_damp_ratio); }
  v2d mu_s() const { return lanes(a.mu_s, b.mu_s); }
  v2d mu_r() const { return lanes(a.mu_r, b.mu_r); }
  v2d eta_r() const { return lanes(a.eta_r, b.eta_r); }
};

/// ContactKinematics, one contact per lane. The velocities are gathered from the packed
/// state (`Dyn`: vx..vz, m, wx..wz, inertia) of the two pairs' bodies where the law uses
/// them, for the same reason.
template <class Dyn>
struct PairKinematicsLanes {
  const Dyn& ia;  ///< lane 0: owner
  const Dyn& ib;  ///< lane 1: owner
  const Dyn& ja;  ///< lane 0: partner
  const Dyn& jb;  ///< lane 1: partner
  V3 n;
  v2d overlap, ci, cj, r_eff, m_eff, i_roll;
  V3 v_rel() const {
    return {lanes(ia.vx, ib.vx) - lanes(ja.vx, jb.vx), lanes(ia.vy, ib.vy) - lanes(ja.vy, jb.vy),
            lanes(ia.vz, ib.vz) - lanes(ja.vz, jb.vz)};
  }
  V3 omega_i() const { return {lanes(ia.wx, ib.wx), lanes(ia.wy, ib.wy), lanes(ia.wz, ib.wz)}; }
  V3 omega_j() const { return {lanes(ja.wx, jb.wx), lanes(ja.wy, jb.wy), lanes(ja.wz, jb.wz)}; }
  V3 arm_omega() const { return omega_i() * ci + omega_j() * cj; }
  V3 omega_rel() const { return omega_i() - omega_j(); }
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
  if (all(len2 != zero) && all(proj2 > zero)) {  // (one mask each: their & is slow)
    spring = rotated;
  } else {
    // A new contact's empty spring stays as it is; one along n is only projected.
    spring = select(len2 == zero, spring, select(proj2 > zero, rotated, in_plane));
  }
}

/// evaluate_contact<kRolling> for two contacts. The shear springs are read from `shear_a`,
/// `shear_b` (3 doubles each) and returned advanced in `shear` (as read in a lane whose
/// pair has no tangential model); `roll` holds both EPSD springs and is advanced in place.
template <RollingKind kRolling, class Kinematics>
inline PairForceLanes evaluate_contact_lanes(const PairCoefficientLanes& c, const Kinematics& k,
                                             double dt, const double* shear_a,
                                             const double* shear_b, V3& shear, V3& roll) {
  const v2d zero{0.0, 0.0};
  const v2d root = vsqrt(k.r_eff * k.overlap);                    // HertzNormal::root
  const v2d fn_el = (4.0 / 3.0) * c.e_star() * root * k.overlap;  // HertzNormal::force
  const v2d vn = dot(k.v_rel(), k.n);
  const v2d s_n = 2.0 * c.e_star() * root;  // HertzNormal::tangent_stiffness
  const v2d gamma_n =
      -2.0 * std::sqrt(5.0 / 6.0) * c.beta() * vsqrt(s_n * k.m_eff);  // RestitutionDamping
  const v2d fn = fn_el - gamma_n * vn;
  PairForceLanes out;
  out.vn = vn;
  out.force = k.n * fn;
  out.rolling = {zero, zero, zero};

  if constexpr (kRolling != RollingKind::none) {
    const V3 omega_rel = k.omega_rel();
    const V3 w = omega_rel - k.n * dot(omega_rel, k.n);
    if constexpr (kRolling == RollingKind::cdt) {  // ConstantTorqueRolling::torque
      const v2d w2 = norm2(w);
      const V3 torque = w * (-c.mu_r() * k.r_eff * fn_el / vsqrt(w2));
      out.rolling = any(w2 == zero) ? select(w2 == zero, out.rolling, torque) : torque;
    } else {
      rotate_into_plane(roll, k.n);
      // EpsdRolling::stiffness of HertzNormal::secant_stiffness, then EpsdRolling::torque.
      const v2d kn = (4.0 / 3.0) * c.e_star() * root;
      const v2d kr = 2.25 * kn * c.mu_r() * c.mu_r() * k.r_eff * k.r_eff;
      const v2d limit = c.mu_r() * k.r_eff * fn_el;
      roll = roll - w * (kr * dt);
      const v2d m2 = norm2(roll);
      const auto capped = m2 > limit * limit;
      const V3 below_cap = roll - w * (2.0 * c.eta_r() * vsqrt(k.i_roll * kr));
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
  const auto sliding_law = c.mu_s() > zero;
  const V3 v_c = k.v_rel() - cross(k.arm_omega(), k.n);
  const V3 v_t = v_c - k.n * dot(v_c, k.n);
  const V3 shear_in = lanes(shear_a, shear_b);
  V3 spring = shear_in;
  rotate_into_plane(spring, k.n);
  const v2d kt = 8.0 * c.g_star() * root;
  const v2d gamma_t = gamma_n * c.tangent_damp_ratio();
  spring = spring + v_t * v2d{dt, dt};
  const V3 damping = v_t * gamma_t;
  V3 ft = spring * (-kt) - damping;
  const v2d limit = c.mu_s() * vabs(fn);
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
    shear = select(sliding_law, spring, shear_in);
  }
  return out;
}

/// What the force pass reads and writes: the packed particle state (`Pos`: x, y, z, r;
/// `Dyn`: vx..vz, m, wx..wz, inertia), the pair table, the neighbour list's history and
/// reactions across blocks, and the force and torque sums of owners and partners.
template <class Pos, class Dyn>
struct PairPass {
  const Pos* pos;
  const Dyn* dyn;
  const std::int32_t* mat;
  const PairCoefficients* table;
  std::size_t nm;  ///< material count (row length of `table`)
  Spring* shear;
  Spring* roll;  ///< EPSD only
  PairReaction* reaction;
  const std::uint32_t* reaction_index;
  std::uint8_t* touching;
  double* sum[6];                     ///< fx, fy, fz, tx, ty, tz of the block's particles
  std::uint32_t base;                 ///< the block's first particle: sum[k][i - base]
  double dt;                          ///< history step (0: evaluate without advancing)
  std::vector<ImpactEvent>* impacts;  ///< onsets are recorded here unless null
};

/// Impact onsets of the (one or two) pairs in `touch[0, n_lanes)`: those not touching
/// before this pass, with their normal energy ½ m* v_n². Rare, so out of line.
[[gnu::noinline]] inline void record_onsets(std::vector<ImpactEvent>& impacts,
                                            const TouchList& touch, std::uint32_t q, int n_lanes,
                                            const std::uint8_t* touching, const std::int32_t* mat,
                                            v2d m_eff, v2d vn) {
  for (int l = 0; l < n_lanes; ++l) {
    const std::uint32_t e = q + static_cast<std::uint32_t>(l);
    if (!touching[touch.slot[e]]) {
      impacts.push_back({mat[touch.i[e]], mat[touch.j[e]], -1, 0.5 * m_eff[l] * vn[l] * vn[l]});
    }
  }
}

/// Force pass over the touching pairs in `touch` found by the geometry pass, two
/// at a time: contact law, history, the owner's sums and the reaction on the partner (added
/// to the partner's sums in the order of the list when both lie in one reaction block, else
/// stored for the gather), impact onsets. A function of its own so that the register allocation
/// of the geometry pass around it does not suffer from this one (and the reverse): inlined
/// together, the geometry pass spilled its separation vector.
template <RollingKind kRolling, class Pos, class Dyn>
[[gnu::noinline]] void pair_force_pass(const TouchList& touch, const PairPass<Pos, Dyn>& p) {
  const Pos* pos = p.pos;
  const Dyn* dyn = p.dyn;
  const std::int32_t* mat = p.mat;
  const PairCoefficients* table = p.table;
  const std::size_t nm = p.nm;
  Spring* shear = p.shear;
  Spring* roll = p.roll;
  PairReaction* reaction = p.reaction;
  const std::uint32_t* reaction_index = p.reaction_index;
  std::uint8_t* touching = p.touching;
  double *fx = p.sum[0], *fy = p.sum[1], *fz = p.sum[2];
  double *tx = p.sum[3], *ty = p.sum[4], *tz = p.sum[5];
  const std::uint32_t base = p.base;
  const double dt = p.dt;
  std::vector<ImpactEvent>* impacts = p.impacts;
  const std::uint32_t n_touch = touch.size;
  for (std::uint32_t q = 0; q < n_touch; q += 2) {
    // Lane 0: pair q; lane 1: pair q + 1.
    const int n_lanes = q + 1 < n_touch ? 2 : 1;  // an odd list's pad is computed, not stored
    const std::uint32_t ia = touch.i[q], ib = touch.i[q + 1];
    const std::uint32_t ja = touch.j[q], jb = touch.j[q + 1];
    const std::uint32_t sa = touch.slot[q], sb = touch.slot[q + 1];
    const Dyn &dia = dyn[ia], &dib = dyn[ib];
    const Dyn &dja = dyn[ja], &djb = dyn[jb];
    const v2d ri = lanes(pos[ia].r, pos[ib].r), rj = lanes(pos[ja].r, pos[jb].r);
    const v2d mi = lanes(dia.m, dib.m), mj = lanes(dja.m, djb.m);
    const v2d cut = ri + rj;
    // R* and m* share one division that does not wait for the square root; both are
    // symmetric in i, j, so the pair's force on j stays the exact negation of that on i.
    const v2d msum = mi + mj;
    const v2d inv_cm = 1.0 / (cut * msum);
    const v2d overlap = cut - TouchList::pair_at(touch.r, q);
    const v2d ci = ri - 0.5 * overlap, cj = rj - 0.5 * overlap;
    PairKinematicsLanes<Dyn> k{dia,
                               dib,
                               dja,
                               djb,
                               {TouchList::pair_at(touch.nx, q), TouchList::pair_at(touch.ny, q),
                                TouchList::pair_at(touch.nz, q)},
                               overlap,
                               ci,
                               cj,
                               ri * rj * (msum * inv_cm),
                               mi * mj * (cut * inv_cm),
                               v2d{}};
    V3 sh;
    V3 rl{};
    if constexpr (kRolling == RollingKind::epsd) {
      k.i_roll = 1.0 / (1.0 / (lanes(dia.inertia, dib.inertia) + mi * ri * ri) +
                        1.0 / (lanes(dja.inertia, djb.inertia) + mj * rj * rj));
      rl = lanes(roll[sa].v, roll[sb].v);
    }
    const PairCoefficients& ca =
        table[static_cast<std::size_t>(mat[ia]) * nm + static_cast<std::size_t>(mat[ja])];
    const PairCoefficients& cb =
        table[static_cast<std::size_t>(mat[ib]) * nm + static_cast<std::size_t>(mat[jb])];
    const PairForceLanes c = evaluate_contact_lanes<kRolling>(PairCoefficientLanes{ca, cb}, k, dt,
                                                              shear[sa].v, shear[sb].v, sh, rl);
    const V3 nt = cross(k.n, c.tangential);
    const V3 ti = c.rolling - nt * ci;
    const V3 tj = -(c.rolling + nt * cj);
    const V3 fj = -c.force;
    // Lane indices are constants (a variable one would go through the stack), and no call
    // comes between the two lanes' stores (everything live across it would be spilled).
    const auto finish = [&](auto lane_constant) __attribute__((always_inline)) {
      constexpr int l = decltype(lane_constant)::value;
      const std::uint32_t sl = l == 0 ? sa : sb, il = l == 0 ? ia : ib, jl = l == 0 ? ja : jb;
      const std::uint32_t oi = il - base;
      fx[oi] += c.force.x[l], fy[oi] += c.force.y[l], fz[oi] += c.force.z[l];
      tx[oi] += ti.x[l], ty[oi] += ti.y[l], tz[oi] += ti.z[l];
      if (NeighborList::same_block(il, jl)) {
        const std::uint32_t oj = jl - base;
        fx[oj] += fj.x[l], fy[oj] += fj.y[l], fz[oj] += fj.z[l];
        tx[oj] += tj.x[l], ty[oj] += tj.y[l], tz[oj] += tj.z[l];
      } else {
        PairReaction& react = reaction[reaction_index[sl]];
        store_lane(fj, l, react.f);
        store_lane(tj, l, react.t);
      }
      store_lane(sh, l, shear[sl].v);
      if constexpr (kRolling == RollingKind::epsd) store_lane(rl, l, roll[sl].v);
    };
    finish(std::integral_constant<int, 0>{});
    if (n_lanes == 2) finish(std::integral_constant<int, 1>{});
    if (impacts) record_onsets(*impacts, touch, q, n_lanes, touching, mat, k.m_eff, c.vn);
    touching[sa] = 1;
    touching[sb] = 1;
  }
}

}  // namespace sagmill::dem::detail
