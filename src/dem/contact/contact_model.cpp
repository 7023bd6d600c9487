#include "sagmill/dem/contact/contact_model.hpp"

#include <cmath>

#include "sagmill/io/error.hpp"

namespace sagmill::dem {
namespace {

void check_name(const std::string& kind, const std::string& value,
                const std::vector<std::string>& allowed) {
  for (const auto& a : allowed) {
    if (a == value) return;
  }
  std::string list;
  for (const auto& a : allowed)
    list += (list.empty() ? "" : ", ") + ("'" + a + "'");
  throw InputError("contact model: unknown " + kind + " sub-model '" + value +
                   "' (allowed: " + list + ")");
}

}  // namespace

ContactModel::ContactModel(const ContactModelSpec& spec) : spec_(spec) {
  check_name("normal", spec.normal, {HertzNormal::kName});
  check_name("damping", spec.damping, {RestitutionDamping::kName, "none"});
  check_name("tangential", spec.tangential, {MindlinTangential::kName, "none"});
  check_name("rolling", spec.rolling, {"none", ConstantTorqueRolling::kName, EpsdRolling::kName});
  damping_ = spec.damping != "none";
  tangential_ = spec.tangential != "none";
  rolling_ = spec.rolling == "none"                         ? RollingKind::none
             : spec.rolling == ConstantTorqueRolling::kName ? RollingKind::cdt
                                                            : RollingKind::epsd;
}

void ContactModel::init(const MaterialTable& materials) {
  n_ = materials.size();
  table_.assign(n_ * n_, PairCoefficients{});
  for (std::size_t a = 0; a < n_; ++a) {
    const Material& ma = materials[static_cast<int>(a)];
    validate_material(ma);
    for (std::size_t b = 0; b < n_; ++b) {
      const Material& mb = materials[static_cast<int>(b)];
      const Interaction in = materials.interaction(static_cast<int>(a), static_cast<int>(b));
      validate_interaction(in, "'" + ma.name + "'-'" + mb.name + "'");
      PairCoefficients& c = table_[a * n_ + b];
      c.e_star = HertzNormal::effective_modulus(ma.youngs_modulus(), ma.poisson,
                                                mb.youngs_modulus(), mb.poisson);
      c.g_star = MindlinTangential::effective_shear_modulus(ma.shear_modulus, ma.poisson,
                                                            mb.shear_modulus, mb.poisson);
      c.beta = damping_ ? RestitutionDamping::beta(in.restitution) : 0.0;
      c.tangent_damp_ratio = std::sqrt(4.0 * c.g_star / c.e_star);
      c.mu_s = tangential_ ? in.sliding_friction : 0.0;
      c.mu_r = rolling_ != RollingKind::none ? in.rolling_friction : 0.0;
      c.eta_r = in.rolling_damping;
    }
  }
}

}  // namespace sagmill::dem
