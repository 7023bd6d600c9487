#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "sagmill/io/config.hpp"
#include "sagmill/io/error.hpp"
#include "test_support.hpp"

namespace {

using sagmill::InputError;
using sagmill::io::Config;
using sagmill::io::Range;

using sagmill::test::error_of;

TEST(Config, ReadsTypedValuesWithDefaults) {
  const auto cfg = Config::parse(
      "[drum]\ndiameter_m = 6\nlifters = 24\nname = \"paper\"\nperiodic = true\n"
      "speeds = [1.3, 1.5]\n",
      "t.toml");
  const auto drum = cfg.root().section("drum");
  EXPECT_DOUBLE_EQ(drum.get_double("diameter_m", 1.0, Range::positive()), 6.0);
  EXPECT_EQ(drum.get_int("lifters", 0, 0, 100), 24);
  EXPECT_EQ(drum.get_string("name", "", {"paper", "other"}), "paper");
  EXPECT_TRUE(drum.get_bool("periodic", false));
  EXPECT_EQ(drum.get_double_array("speeds", {}), (std::vector<double>{1.3, 1.5}));
  EXPECT_DOUBLE_EQ(drum.get_double("length_m", 4.0), 4.0);
  EXPECT_DOUBLE_EQ(cfg.root().section("absent").get_double("x", 7.0), 7.0);
  EXPECT_NO_THROW(cfg.reject_unknown_keys());
}

TEST(Config, OutOfRangeNamesFileKeyValueAndRange) {
  const auto cfg = Config::parse("[drum]\ndiameter_m = -6.0\n", "mill.toml");
  const std::string msg = error_of(
      [&] { cfg.root().section("drum").get_double("diameter_m", 1.0, Range::positive()); });
  EXPECT_NE(msg.find("mill.toml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("drum.diameter_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsAnError) {
  const auto cfg = Config::parse("n = \"many\"\nflag = 1\nx = [1, \"a\"]\n", "t.toml");
  EXPECT_NE(error_of([&] { cfg.root().get_int("n", 0); }).find("expected an integer"),
            std::string::npos);
  EXPECT_THROW(cfg.root().get_bool("flag", false), InputError);
  EXPECT_THROW(cfg.root().get_double_array("x", {}), InputError);
  EXPECT_THROW(cfg.root().get_string("n", "", {"few"}), InputError);
}

TEST(Config, UnknownKeySuggestsNearestKnownKey) {
  const auto cfg = Config::parse("[drum]\ndiamter_m = 6.0\n", "mill.toml");
  cfg.root().section("drum").get_double("diameter_m", 6.0);
  const std::string msg = error_of([&] { cfg.reject_unknown_keys(); });
  EXPECT_NE(msg.find("unknown key 'drum.diamter_m'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'drum.diameter_m'"), std::string::npos) << msg;
}

TEST(Config, UnknownSectionIsAnError) {
  const auto cfg = Config::parse("[drun]\nx = 1\n", "mill.toml");
  cfg.root().section("drum");
  const std::string msg = error_of([&] { cfg.reject_unknown_keys(); });
  EXPECT_NE(msg.find("did you mean 'drum'"), std::string::npos) << msg;
}

TEST(Config, SyntaxErrorHasLineAndColumn) {
  const std::string msg = error_of([] { Config::parse("a = 1\nb = = 2\n", "bad.toml"); });
  EXPECT_NE(msg.find("bad.toml:2:"), std::string::npos) << msg;
}

TEST(Config, ArrayOfTables) {
  const auto cfg = Config::parse(
      "[[material]]\nname=\"ore\"\n[[material]]\nname=\"steel\"\n"
      "oops=1\n",
      "t.toml");
  const auto mats = cfg.root().section_array("material");
  ASSERT_EQ(mats.size(), 2u);
  EXPECT_EQ(mats[1].get_string("name", ""), "steel");
  mats[0].get_string("name", "");
  const std::string msg = error_of([&] { cfg.reject_unknown_keys(); });
  EXPECT_NE(msg.find("material[1].oops"), std::string::npos) << msg;
}

TEST(Config, MissingRequiredKey) {
  const auto cfg = Config::parse("", "t.toml");
  EXPECT_NE(error_of([&] { cfg.root().require_double("radius_m"); }).find("required"),
            std::string::npos);
}

TEST(Config, NearestWordNeedsPlausibleTypo) {
  EXPECT_EQ(sagmill::io::nearest_word("speeed", {"speed", "size"}).value_or(""), "speed");
  EXPECT_FALSE(sagmill::io::nearest_word("completely_else", {"speed", "size"}).has_value());
}

}  // namespace
