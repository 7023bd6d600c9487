#include <gtest/gtest.h>

#include <algorithm>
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

TEST(ConfigSchema, OffByDefault) {
  const auto cfg = Config::parse("x = 1.0\n", "t.toml");
  (void)cfg.root().get_double("x", 2.0);
  EXPECT_TRUE(cfg.schema().empty());
}

TEST(ConfigSchema, RecordsTypeDefaultRangeAndRequired) {
  const auto cfg = Config::parse("[[tube]]\nlength_m = 2.0\n[[tube]]\n", "t.toml");
  cfg.record_schema();
  const auto root = cfg.root();
  const auto drum = root.section("drum");
  (void)drum.get_double("diameter_m", 6.0, Range::positive());
  (void)drum.get_int("lifters", 24, 0, 100);
  (void)drum.get_bool("periodic", false);
  (void)drum.get_string("wall", "mesh", {"mesh", "cylinder"});
  (void)drum.get_double_array("g_m_s2", {0.0, -9.81});
  for (const auto& t : root.section_array("tube"))
    (void)t.get_double("length_m", 1.0);
  EXPECT_THROW((void)root.require_double("radius_m", Range::non_negative()), InputError);

  const auto schema = cfg.schema();
  std::vector<std::string> keys;
  for (const auto& e : schema)
    keys.push_back(e.key);
  // Sorted; both tables of the array merge into one "tube[]" entry.
  EXPECT_EQ(keys, (std::vector<std::string>{"drum", "drum.diameter_m", "drum.g_m_s2",
                                            "drum.lifters", "drum.periodic", "drum.wall",
                                            "radius_m", "tube", "tube[].length_m"}));
  const auto find = [&](const std::string& k) {
    return *std::find_if(schema.begin(), schema.end(), [&](const auto& e) { return e.key == k; });
  };
  using sagmill::io::ValueType;
  EXPECT_EQ(find("drum.diameter_m").type, ValueType::number);
  EXPECT_EQ(find("drum.diameter_m").defaults, std::vector<std::string>{"6"});
  EXPECT_EQ(find("drum.diameter_m").allowed, std::vector<std::string>{"> 0"});
  EXPECT_EQ(find("drum.lifters").allowed, std::vector<std::string>{"[0, 100]"});
  EXPECT_EQ(find("drum.periodic").defaults, std::vector<std::string>{"false"});
  EXPECT_EQ(find("drum.wall").allowed, std::vector<std::string>{"\"mesh\", \"cylinder\""});
  EXPECT_EQ(find("drum.g_m_s2").type, ValueType::number_array);
  EXPECT_EQ(find("tube").type, ValueType::table_array);
  EXPECT_TRUE(find("radius_m").required);
  EXPECT_FALSE(find("radius_m").optional);
  EXPECT_TRUE(find("radius_m").defaults.empty());
  EXPECT_FALSE(find("drum.lifters").required);
}

TEST(ConfigSchema, CaptureCollectsConfigsParsedInScopeAndMerges) {
  sagmill::io::SchemaCapture capture;
  for (const char* mode : {"a", "b"}) {
    const auto cfg = Config::parse(std::string("w = 2.0\nmode = \"") + mode + "\"\n", "m.toml");
    const auto root = cfg.root();
    if (root.get_string("mode", "a") == "a") {
      (void)root.get_double("w", 1.0);
    } else {
      (void)root.require_double("w");
      (void)root.get_double("t", 0.5);
    }
  }
  const auto schema = capture.schema_of("m.toml");
  ASSERT_EQ(schema.size(), 3u);
  EXPECT_EQ(schema[2].key, "w");
  EXPECT_TRUE(schema[2].required);  // in mode b
  EXPECT_TRUE(schema[2].optional);  // in mode a
  EXPECT_EQ(schema[2].defaults, std::vector<std::string>{"1"});
  EXPECT_EQ(capture.configs().size(), 1u);
}

}  // namespace
