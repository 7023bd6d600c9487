// Materials, interactions, mixing, the shipped Table 1 file and parameter rejection.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_setup.hpp"
#include "sagmill/dem/contact/contact_model.hpp"
#include "sagmill/dem/contact/material.hpp"
#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::dem;
using sagmill::InputError;

using sagmill::test::error_of;

TEST(Materials, BadBulkPropertiesAreRejectedWithTheValue) {
  MaterialTable t;
  auto msg = error_of([&] { t.add({"rock", 2600, -1e7, 0.3}); });
  EXPECT_NE(msg.find("shear modulus"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1e+07"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rock"), std::string::npos) << msg;
  msg = error_of([&] { t.add({"rock", 2600, 1e7, 0.5}); });
  EXPECT_NE(msg.find("Poisson"), std::string::npos) << msg;
  EXPECT_FALSE(error_of([&] { t.add({"rock", 2600, 1e7, -1.0}); }).empty());
  EXPECT_FALSE(error_of([&] { t.add({"rock", 0.0, 1e7, 0.3}); }).empty());
  EXPECT_FALSE(error_of([&] { t.add({"", 2600, 1e7, 0.3}); }).empty());
  EXPECT_EQ(t.size(), 0u);
  t.add({"rock", 2600, 1e7, 0.3});
  EXPECT_FALSE(error_of([&] { t.add({"rock", 2600, 1e7, 0.3}); }).empty());  // duplicate
}

TEST(Materials, BadInteractionsAreRejected) {
  MaterialTable t;
  t.add({"rock", 2600, 1e7, 0.3});
  for (const double e : {0.0, -0.2, 1.01}) {
    const auto msg = error_of([&] { t.set_interaction(0, 0, test::pair(e, 0.5)); });
    EXPECT_NE(msg.find("restitution"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(0, 1]"), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([&] { t.set_interaction(0, 0, test::pair(0.5, -0.1)); }).find("sliding"),
            std::string::npos);
  EXPECT_NE(error_of([&] { t.set_interaction(0, 0, test::pair(0.5, 0.1, -1.0)); }).find("rolling"),
            std::string::npos);
  EXPECT_NO_THROW(t.set_interaction(0, 0, test::pair(1.0, 0.0)));
}

TEST(Materials, UnsetPairsMixByGeometricMean) {
  MaterialTable t;
  t.add({"a", 2600, 1e7, 0.3});
  t.add({"b", 7800, 1e10, 0.3});
  t.add({"c", 7800, 1e10, 0.3});
  t.set_interaction("a", "a", test::pair(0.4, 0.5, 0.1));
  t.set_interaction("b", "b", test::pair(0.9, 0.2, 0.01));
  const Interaction ab = t.interaction(0, 1);
  EXPECT_DOUBLE_EQ(ab.restitution, std::sqrt(0.4 * 0.9));
  EXPECT_DOUBLE_EQ(ab.sliding_friction, std::sqrt(0.5 * 0.2));
  EXPECT_DOUBLE_EQ(ab.rolling_friction, std::sqrt(0.1 * 0.01));
  t.set_interaction("b", "a", test::pair(0.3, 0.6));
  EXPECT_DOUBLE_EQ(t.interaction(0, 1).restitution, 0.3);  // explicit wins, either order
  const auto msg = error_of([&] { (void)t.interaction(0, 2); });
  EXPECT_NE(msg.find("'c'"), std::string::npos) << msg;
  EXPECT_FALSE(error_of([&] { (void)t.id("d"); }).empty());
}

TEST(Materials, ShippedPaperTableOne) {
  const MaterialTable t = load_materials(sagmill::test::data_path("materials/paper-table1.toml"));
  ASSERT_EQ(t.size(), 3u);
  const Material& ore = t[t.id("ore")];
  EXPECT_EQ(ore.density, 2678.0);
  EXPECT_EQ(ore.shear_modulus, 2.3e7);
  EXPECT_EQ(ore.poisson, 0.3);
  const Material& steel = t[t.id("steel")];
  EXPECT_EQ(steel.density, 7850.0);
  EXPECT_EQ(steel.shear_modulus, 1e10);
  EXPECT_EQ(steel.poisson, 0.3);
  EXPECT_NO_THROW(t[t.id("liner")]);
  ContactModel model;
  EXPECT_NO_THROW(model.init(t));  // every pair resolvable and valid
  EXPECT_EQ(t.interaction(t.id("ore"), t.id("ore")).restitution, 0.5);
}

TEST(Materials, ConfigRejectsOutOfRangeAndUnknownKeys) {
  const auto bad = sagmill::io::Config::parse(
      "[[material]]\nname = \"ore\"\ndensity_kg_m3 = 2678\nshear_modulus_pa = 2.3e7\n"
      "poisson = 0.6\n",
      "bad.toml");
  EXPECT_THROW(read_materials(bad.root()), InputError);
  const auto typo = sagmill::io::Config::parse(
      "[[material]]\nname = \"ore\"\ndensity_kg_m3 = 2678\nshear_modulus_pa = 2.3e7\n"
      "poisson = 0.3\npoison = 0.3\n",
      "typo.toml");
  (void)read_materials(typo.root());
  EXPECT_THROW(typo.reject_unknown_keys(), InputError);
}

TEST(ContactModel, UnknownSubModelNamesAreRejected) {
  ContactModelSpec s;
  s.rolling = "viscous";
  const auto msg = error_of([&] { ContactModel m(s); });
  EXPECT_NE(msg.find("viscous"), std::string::npos) << msg;
  EXPECT_NE(msg.find("epsd"), std::string::npos) << msg;
  s = {};
  s.normal = "hooke";
  EXPECT_FALSE(error_of([&] { ContactModel m(s); }).empty());
  s = {};
  s.tangential = "none";
  s.damping = "none";
  ContactModel m(s);
  m.init(test::table1(test::pair(0.5, 0.5)));
  EXPECT_EQ(m.pair(0, 0).mu_s, 0.0);
  EXPECT_EQ(m.pair(0, 1).beta, 0.0);
}

TEST(ContactModel, PairTableHoldsMixedModuli) {
  ContactModel m;
  const MaterialTable t = test::table1(test::pair(0.5, 0.4, 0.05));
  m.init(t);
  const PairCoefficients& c = m.pair(test::kOre, test::kSteel);
  EXPECT_DOUBLE_EQ(c.e_star, HertzNormal::effective_modulus(t[0].youngs_modulus(), 0.3,
                                                            t[1].youngs_modulus(), 0.3));
  EXPECT_DOUBLE_EQ(c.g_star, 1.0 / ((2 - 0.3) / 2.3e7 + (2 - 0.3) / 1e10));
  EXPECT_DOUBLE_EQ(c.beta, RestitutionDamping::beta(0.5));
  EXPECT_EQ(c.mu_s, 0.4);
  EXPECT_EQ(c.mu_r, 0.05);
}

}  // namespace
