// The pair pass evaluates its contacts two at a time (src/dem/engine/pair_kernel.hpp): the one
// contact law (contact_law.hpp) instantiated for the 2-lane type must give, in each lane, the
// bits of its double instantiation (evaluate_contact, as the walls call it). Random contacts
// of every kind, two per call: sticking and sliding, fresh (empty) and loaded springs, a
// spring along the normal, frictionless pairs next to frictional ones and in both lanes,
// rolling at rest, EPSD at and below its cap, and the pad of an odd list (lane 1 a copy of
// lane 0).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "dem/engine/pair_kernel.hpp"
#include "dem_test_setup.hpp"

namespace sagmill::dem {
namespace {

using namespace test;
using detail::PairKinematicsLanes;
using detail::TwoPairs;
using detail::v2d;

struct Dyn {
  double vx, vy, vz, m, wx, wy, wz, inertia;
};

struct Contact {
  Dyn i, j;
  ContactKinematics k;  // n, overlap, r_eff, m_eff, i_roll (the rest from i, j)
  double ci = 0.0, cj = 0.0;
  int mat_i = 0, mat_j = 0;
  double shear[3] = {0.0, 0.0, 0.0};
  double roll[3] = {0.0, 0.0, 0.0};
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same(const Vec3& lane_value, const Vec3& scalar, const char* what, int trial) {
  EXPECT_TRUE(same_bits(lane_value.x, scalar.x) && same_bits(lane_value.y, scalar.y) &&
              same_bits(lane_value.z, scalar.z))
      << what << " differs in trial " << trial << ": (" << lane_value.x << ", " << lane_value.y
      << ", " << lane_value.z << ") vs (" << scalar.x << ", " << scalar.y << ", " << scalar.z
      << ")";
}

class PairKernel : public ::testing::Test {
 protected:
  void SetUp() override {
    // ore, steel, liner as in Table 1; the ore–ore pair without friction, so that lanes
    // with and without a tangential law meet in one call.
    MaterialTable t = table1(pair(0.5, 0.5, 0.05));
    t.set_interaction(kOre, kOre, pair(0.3, 0.0, 0.08));
    t.set_interaction(kOre, kSteel, pair(0.6, 0.4, 0.02));
    materials_ = t;
  }

  Contact random_contact(std::mt19937_64& rng, bool frictionless) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
    Contact c;
    const int kinds[3] = {kOre, kSteel, kLiner};
    c.mat_i = kinds[rng() % 3];
    c.mat_j = kinds[rng() % 3];
    if (frictionless) c.mat_i = c.mat_j = kOre;
    Vec3 n{u(rng), u(rng), u(rng)};
    n = n * (1.0 / norm(n));
    const double ri = 0.02 + 0.06 * pos(rng), rj = 0.02 + 0.06 * pos(rng);
    const double mi = 7.0 * ri * ri * ri * 1e3, mj = 7.0 * rj * rj * rj * 1e3;
    c.i = {2 * u(rng),  2 * u(rng),  2 * u(rng),  mi,
           20 * u(rng), 20 * u(rng), 20 * u(rng), 0.4 * mi * ri * ri};
    c.j = {2 * u(rng),  2 * u(rng),  2 * u(rng),  mj,
           20 * u(rng), 20 * u(rng), 20 * u(rng), 0.4 * mj * rj * rj};
    const int kind = static_cast<int>(rng() % 6);
    if (kind == 0) {  // rolling at rest: equal spins
      c.j.wx = c.i.wx, c.j.wy = c.i.wy, c.j.wz = c.i.wz;
    }
    c.k.n = n;
    c.k.overlap = 1e-5 + 2e-3 * pos(rng);
    c.ci = ri - 0.5 * c.k.overlap;
    c.cj = rj - 0.5 * c.k.overlap;
    c.k.r_eff = ri * rj / (ri + rj);
    c.k.m_eff = mi * mj / (mi + mj);
    c.k.i_roll = 1.0 / (1.0 / (c.i.inertia + mi * ri * ri) + 1.0 / (c.j.inertia + mj * rj * rj));
    c.k.v_rel = Vec3{c.i.vx - c.j.vx, c.i.vy - c.j.vy, c.i.vz - c.j.vz};
    const Vec3 wi{c.i.wx, c.i.wy, c.i.wz}, wj{c.j.wx, c.j.wy, c.j.wz};
    c.k.arm_omega = wi * c.ci + wj * c.cj;
    c.k.omega_rel = wi - wj;
    // Springs: empty (new contact), small (sticking), huge (sliding), along n.
    const double scale = kind == 1 ? 0.0 : (kind == 2 ? 1e-1 : (kind == 3 ? 1e-6 : 1e-4));
    for (int a = 0; a < 3; ++a) {
      c.shear[a] = scale * u(rng);
      c.roll[a] = (kind == 4 ? 1e3 : 1.0) * u(rng);
    }
    if (kind == 5) {
      c.shear[0] = 1e-4 * n.x, c.shear[1] = 1e-4 * n.y, c.shear[2] = 1e-4 * n.z;
    }
    return c;
  }

  template <RollingKind kRolling>
  void compare(const char* rolling, int trials) {
    SimulationSettings s;
    s.model.rolling = rolling;
    ContactModel model(s.model);
    model.init(materials_);
    std::mt19937_64 rng(20261212);
    const double dt = 2.5e-5;
    for (int trial = 0; trial < trials; ++trial) {
      // Now and then no lane has friction (the law skips its tangential part), or lane 1
      // is the pad of an odd list.
      const bool frictionless = trial % 11 == 0;
      Contact c[2] = {random_contact(rng, frictionless), random_contact(rng, frictionless)};
      if (trial % 7 == 0) c[1] = c[0];
      // The double instantiation, one contact at a time.
      ContactForces want[2];
      double want_shear[2][3], want_roll[2][3];
      for (int l = 0; l < 2; ++l) {
        std::memcpy(want_shear[l], c[l].shear, sizeof c[l].shear);
        std::memcpy(want_roll[l], c[l].roll, sizeof c[l].roll);
        want[l] = evaluate_contact<kRolling>(model.pair(c[l].mat_i, c[l].mat_j), c[l].k, dt,
                                             want_shear[l], want_roll[l]);
      }
      // The 2-lane instantiation, both in one call.
      const CoefficientAccess<TwoPairs> coef{
          {model.pair(c[0].mat_i, c[0].mat_j), model.pair(c[1].mat_i, c[1].mat_j)}};
      const PairKinematicsLanes<Dyn> kin{
          c[0].i,
          c[1].i,
          c[0].j,
          c[1].j,
          {detail::lanes(c[0].k.n.x, c[1].k.n.x), detail::lanes(c[0].k.n.y, c[1].k.n.y),
           detail::lanes(c[0].k.n.z, c[1].k.n.z)},
          detail::lanes(c[0].k.overlap, c[1].k.overlap),
          detail::lanes(c[0].ci, c[1].ci),
          detail::lanes(c[0].cj, c[1].cj),
          detail::lanes(c[0].k.r_eff, c[1].k.r_eff),
          detail::lanes(c[0].k.m_eff, c[1].k.m_eff),
          detail::lanes(c[0].k.i_roll, c[1].k.i_roll),
          c[0].shear,
          c[1].shear,
          c[0].roll,
          c[1].roll};
      detail::V3 shear, roll;
      const ContactForcesOf<v2d> got = contact_law<kRolling>(coef, kin, dt, shear, roll);
      for (int l = 0; l < 2; ++l) {
        expect_same(detail::lane(got.force, l), want[l].force, "force", trial);
        expect_same(detail::lane(got.tangential, l), want[l].tangential, "tangential", trial);
        EXPECT_TRUE(same_bits(got.vn[l], want[l].vn)) << "normal speed differs in trial " << trial;
        if constexpr (kRolling != RollingKind::none) {
          expect_same(detail::lane(got.rolling, l), want[l].rolling, "rolling torque", trial);
        }
        expect_same(detail::lane(shear, l),
                    Vec3{want_shear[l][0], want_shear[l][1], want_shear[l][2]}, "shear spring",
                    trial);
        if constexpr (kRolling == RollingKind::epsd) {
          expect_same(detail::lane(roll, l),
                      Vec3{want_roll[l][0], want_roll[l][1], want_roll[l][2]}, "rolling spring",
                      trial);
        }
      }
      if (HasFailure()) return;  // one trial's report is enough
    }
  }

  MaterialTable materials_;
};

TEST_F(PairKernel, TwoLaneLawEqualsScalarLawBitForBitWithoutRolling) {
  compare<RollingKind::none>("none", 20000);
}

TEST_F(PairKernel, TwoLaneLawEqualsScalarLawBitForBitWithConstantTorqueRolling) {
  compare<RollingKind::cdt>("cdt", 20000);
}

TEST_F(PairKernel, TwoLaneLawEqualsScalarLawBitForBitWithEpsdRolling) {
  compare<RollingKind::epsd>("epsd", 20000);
}

}  // namespace
}  // namespace sagmill::dem
