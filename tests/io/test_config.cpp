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

// Found by tests/fuzz/fuzz_config: toml++ 3.3 reaches undefined behaviour on a non-ASCII
// character where it looks for whitespace (upstream marzer/tomlplusplus#190, #295). Such text
// is refused before the parser sees it, with line and column; non-ASCII text in comments and
// strings still reads.
TEST(Config, NonAsciiOutsideStringsAndCommentsIsRefusedBeforeTheParser) {
  const std::string in_header =
      error_of([] { Config::parse("[drum\xd1\x93lifters]\n", "u.toml"); });
  EXPECT_NE(in_header.find("u.toml:1:6: a non-ASCII character outside a string or comment"),
            std::string::npos)
      << in_header;
  const std::string bare = error_of([] { Config::parse("\xcc\xaa", "u.toml"); });
  EXPECT_NE(bare.find("u.toml:1:1: a non-ASCII"), std::string::npos) << bare;
  const std::string after = error_of([] { Config::parse("x = 1 \xc2\xa1\n", "u.toml"); });
  EXPECT_NE(after.find("u.toml:1:7"), std::string::npos) << after;
  // A backslash before a non-ASCII character is no escape (the parser asks if it is a blank).
  const std::string escape = error_of([] { Config::parse("\"\"\"\\\xef\xb9\xbf", "u.toml"); });
  EXPECT_NE(escape.find("u.toml:1:5: a non-ASCII character after a backslash"), std::string::npos)
      << escape;
  const std::string escape1 = error_of([] { Config::parse("s = \"\\\xc2\xa7\"", "u.toml"); });
  EXPECT_NE(escape1.find("u.toml:1:7: a non-ASCII character after a backslash"), std::string::npos)
      << escape1;
  // A bracket inside a bare value opens no array, nor its quote a string.
  const std::string bracket = error_of([] { Config::parse("e=2[\"\xef\xb9\xbf", "u.toml"); });
  EXPECT_NE(bracket.find("u.toml:1:6: a non-ASCII"), std::string::npos) << bracket;
  // A quote inside a bare value opens no string (the parser reads on through it).
  const std::string quote = error_of([] { Config::parse("c=1'\xc2\xa7", "u.toml"); });
  EXPECT_NE(quote.find("u.toml:1:5: a non-ASCII"), std::string::npos) << quote;
  const std::string continued =
      error_of([] { Config::parse("s = \"\"\"\\\n\xc2\xa7\"\"\"\n", "u.toml"); });
  EXPECT_NE(continued.find("u.toml:2:1: a non-ASCII character right after a line-ending "
                           "backslash"),
            std::string::npos)
      << continued;
  // Found by the fuzzer too: a quote after a bare key's character once looped for ever.
  EXPECT_NE(error_of([] { Config::parse("\x19'", "u.toml"); }), "");
  // Where TOML allows them, they read.
  const auto cfg = Config::parse(
      "# \xce\xa6 6 \xc3\x97 4 m\nname = \"\xce\xa6\" # \xc2\xa7\nlit = '\xc2\xa7'\n"
      "ml = \"\"\"\n\xc2\xa7 \\\n  x\"\"\"\nml2 = '''\xc2\xa7\n\xc2\xa7'''\n\"k\xc2\xa7\" = 1\n",
      "ok.toml");
  EXPECT_EQ(cfg.root().get_string("name", ""), "\xce\xa6");
  EXPECT_EQ(cfg.root().get_string("ml", ""), "\xc2\xa7 x");
  EXPECT_EQ(cfg.root().get_string("ml2", ""), "\xc2\xa7\n\xc2\xa7");
}

// Found by tests/fuzz/fuzz_config: the message for a table or array given where a number
// belongs printed it through toml++'s formatter, undefined behaviour for inf and nan inside.
TEST(Config, AContainerWithInfOrNanGivenForANumberIsDescribedWithoutPrintingIt) {
  const auto cfg = Config::parse("w = { y = [1, -inf, nan] }\nv = [inf]\nu = nan\n", "n.toml");
  const auto root = cfg.root();
  EXPECT_NE(error_of([&] { root.get_double("w", 1.0); }).find("got a table (a table of 1 key)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { root.get_int("v", 1); }).find("got an array (an array of 1 element)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { root.get_string("u", ""); }).find("got a number (nan)"),
            std::string::npos);
}

}  // namespace
