#pragma once
// The sphere–sphere force pass of Simulation::pair_forces: a loop over the touching pairs
// that evaluates the one contact law (contact_law.hpp) for two contacts at once, in the
// 2-lane type of dem/contact/two_lanes.hpp, and adds the results to the bodies' sums.
#include <cstdint>
#include <type_traits>
#include <vector>

#include "dem/contact/two_lanes.hpp"
#include "sagmill/dem/contact/contact_law.hpp"
#include "sagmill/dem/engine/impact_event.hpp"
#include "sagmill/dem/engine/neighbor_list.hpp"

namespace sagmill::dem::detail {

/// Touching pairs collected by the geometry pass before the force pass runs over them
/// (even, so that only a chunk's last batch can leave a lane empty).
constexpr std::uint32_t kTouchBlock = 64;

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

/// The coefficient gather of two contacts (lane 0: `a`, lane 1: `b`), for CoefficientAccess.
struct TwoPairs {
  const PairCoefficients& a;
  const PairCoefficients& b;
  v2d operator()(double PairCoefficients::*m) const { return lanes(a.*m, b.*m); }
};

/// OneContact (contact_law.hpp) for two contacts, one per lane. The velocities are gathered from
/// the packed state (`Dyn`: vx..vz, m, wx..wz, inertia) of the two pairs' bodies where the law uses
/// them, and the springs from the history where it uses them, so that neither stays live
/// (and spilled) through the law.
template <class Dyn>
struct PairKinematicsLanes {
  using Lane = v2d;
  const Dyn& ia;  ///< lane 0: owner
  const Dyn& ib;  ///< lane 1: owner
  const Dyn& ja;  ///< lane 0: partner
  const Dyn& jb;  ///< lane 1: partner
  V3 normal;
  v2d delta, ci, cj, reduced_radius, reduced_mass, rolling_inertia;
  const double* shear_a;  ///< 3 doubles each
  const double* shear_b;
  const double* roll_a;  ///< EPSD only
  const double* roll_b;
  const V3& n() const { return normal; }
  v2d overlap() const { return delta; }
  v2d r_eff() const { return reduced_radius; }
  v2d m_eff() const { return reduced_mass; }
  v2d i_roll() const { return rolling_inertia; }
  V3 v_rel() const {
    return {lanes(ia.vx, ib.vx) - lanes(ja.vx, jb.vx), lanes(ia.vy, ib.vy) - lanes(ja.vy, jb.vy),
            lanes(ia.vz, ib.vz) - lanes(ja.vz, jb.vz)};
  }
  V3 omega_i() const { return {lanes(ia.wx, ib.wx), lanes(ia.wy, ib.wy), lanes(ia.wz, ib.wz)}; }
  V3 omega_j() const { return {lanes(ja.wx, jb.wx), lanes(ja.wy, jb.wy), lanes(ja.wz, jb.wz)}; }
  V3 arm_omega() const { return omega_i() * ci + omega_j() * cj; }
  V3 omega_rel() const { return omega_i() - omega_j(); }
  V3 shear() const { return lanes(shear_a, shear_b); }
  V3 roll() const { return lanes(roll_a, roll_b); }
};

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
    v2d i_roll{};
    const double *roll_a = nullptr, *roll_b = nullptr;
    if constexpr (kRolling == RollingKind::epsd) {
      i_roll = 1.0 / (1.0 / (lanes(dia.inertia, dib.inertia) + mi * ri * ri) +
                      1.0 / (lanes(dja.inertia, djb.inertia) + mj * rj * rj));
      roll_a = roll[sa].v, roll_b = roll[sb].v;
    }
    const PairKinematicsLanes<Dyn> k{
        dia,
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
        i_roll,
        shear[sa].v,
        shear[sb].v,
        roll_a,
        roll_b};
    const PairCoefficients& ca =
        table[static_cast<std::size_t>(mat[ia]) * nm + static_cast<std::size_t>(mat[ja])];
    const PairCoefficients& cb =
        table[static_cast<std::size_t>(mat[ib]) * nm + static_cast<std::size_t>(mat[jb])];
    V3 sh, rl;
    const ContactForcesOf<v2d> c =
        contact_law<kRolling>(CoefficientAccess<TwoPairs>{{ca, cb}}, k, dt, sh, rl);
    const V3 nt = cross(k.n(), c.tangential);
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
    if (impacts) record_onsets(*impacts, touch, q, n_lanes, touching, mat, k.m_eff(), c.vn);
    touching[sa] = 1;
    touching[sb] = 1;
  }
}

}  // namespace sagmill::dem::detail
