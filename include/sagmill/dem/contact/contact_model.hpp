#pragma once
// The Hertz–Mindlin contact law assembled from its sub-models (normal, damping,
// tangential, rolling), each chosen by name. `init` checks every parameter and
// precomputes the per-material-pair constants the hot loop reads.
#include <cstddef>
#include <string>
#include <vector>

#include "sagmill/dem/contact/damping_restitution.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/dem/contact/normal_hertz.hpp"
#include "sagmill/dem/contact/rolling_cdt.hpp"
#include "sagmill/dem/contact/rolling_epsd.hpp"
#include "sagmill/dem/contact/tangential_mindlin.hpp"
#include "sagmill/dem/vec3.hpp"

namespace sagmill::dem {

/// Sub-model names: normal "hertz"; damping "restitution" | "none"; tangential
/// "mindlin" | "none"; rolling "none" | "cdt" | "epsd".
struct ContactModelSpec {
  std::string normal = "hertz";
  std::string damping = "restitution";
  std::string tangential = "mindlin";
  std::string rolling = "cdt";
};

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

struct ContactForces {
  Vec3 force;       ///< total force on i
  Vec3 tangential;  ///< its tangential part (acts at the contact point)
  Vec3 rolling;     ///< rolling-resistance torque on i (j gets the opposite)
};

/// Evaluates the contact and advances its history (`shear`, `roll`: 3 doubles each).
/// dt = 0 evaluates without advancing the springs (used for the forces at t = 0).
template <RollingKind kRolling>
inline ContactForces evaluate_contact(const PairCoefficients& c, const ContactKinematics& k,
                                      double dt, double* shear, double* roll) {
  const double root = HertzNormal::root(k.r_eff, k.overlap);
  const double fn_el = HertzNormal::force(c.e_star, root, k.overlap);
  const double vn = dot(k.v_rel, k.n);
  const double gamma_n = RestitutionDamping::coefficient(
      c.beta, HertzNormal::tangent_stiffness(c.e_star, root), k.m_eff);
  // No tensile cut-off: the attractive tail near separation is what makes the recovered
  // restitution equal e exactly.
  const double fn = fn_el - gamma_n * vn;
  ContactForces out;
  out.force = k.n * fn;

  if constexpr (kRolling != RollingKind::none) {
    const Vec3 w = k.omega_rel - k.n * dot(k.omega_rel, k.n);
    if constexpr (kRolling == RollingKind::cdt) {
      out.rolling = ConstantTorqueRolling::torque(w, c.mu_r, k.r_eff, fn_el);
    } else {
      Vec3 spring{roll[0], roll[1], roll[2]};
      MindlinTangential::rotate_into_plane(spring, k.n);
      const double kr =
          EpsdRolling::stiffness(HertzNormal::secant_stiffness(c.e_star, root), c.mu_r, k.r_eff);
      out.rolling =
          EpsdRolling::torque(spring, w, dt, kr, c.mu_r * k.r_eff * fn_el, c.eta_r, k.i_roll);
      roll[0] = spring.x;
      roll[1] = spring.y;
      roll[2] = spring.z;
    }
  } else {
    (void)roll;
  }
  if (c.mu_s > 0.0) {
    const Vec3 v_c = k.v_rel - cross(k.arm_omega, k.n);
    const Vec3 v_t = v_c - k.n * dot(v_c, k.n);
    Vec3 spring{shear[0], shear[1], shear[2]};
    MindlinTangential::rotate_into_plane(spring, k.n);
    const double kt = MindlinTangential::stiffness(c.g_star, root);
    out.tangential = MindlinTangential::force(spring, v_t, dt, kt, gamma_n * c.tangent_damp_ratio,
                                              c.mu_s, std::fabs(fn));
    out.force += out.tangential;
    shear[0] = spring.x;
    shear[1] = spring.y;
    shear[2] = spring.z;
  }

  return out;
}

class ContactModel {
 public:
  /// Checks the sub-model names; InputError naming the bad one and the allowed names.
  explicit ContactModel(const ContactModelSpec& spec = {});

  /// Validates every material and (explicit or mixed) interaction and builds the pair
  /// table. InputError naming the pair and value on a bad parameter.
  void init(const MaterialTable& materials);

  const ContactModelSpec& spec() const { return spec_; }
  RollingKind rolling() const { return rolling_; }
  bool damping() const { return damping_; }
  bool tangential() const { return tangential_; }
  std::size_t material_count() const { return n_; }
  const PairCoefficients& pair(int a, int b) const {
    return table_[static_cast<std::size_t>(a) * n_ + static_cast<std::size_t>(b)];
  }
  const PairCoefficients* table() const { return table_.data(); }

 private:
  ContactModelSpec spec_;
  RollingKind rolling_ = RollingKind::cdt;
  bool damping_ = true;
  bool tangential_ = true;
  std::size_t n_ = 0;
  std::vector<PairCoefficients> table_;
};

}  // namespace sagmill::dem
