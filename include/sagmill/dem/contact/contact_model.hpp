#pragma once
// The choice of the contact law's sub-models (normal, damping, tangential, rolling), each
// by name, and the per-material-pair constants the law reads (the law itself:
// contact_law.hpp). `init` checks every parameter and precomputes the table.
#include <cstddef>
#include <string>
#include <vector>

#include "sagmill/dem/contact/contact_law.hpp"
#include "sagmill/dem/contact/material.hpp"

namespace sagmill::dem {

/// Sub-model names: normal "hertz"; damping "restitution" | "none"; tangential
/// "mindlin" | "none"; rolling "none" | "cdt" | "epsd".
struct ContactModelSpec {
  std::string normal = "hertz";
  std::string damping = "restitution";
  std::string tangential = "mindlin";
  std::string rolling = "cdt";
};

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
