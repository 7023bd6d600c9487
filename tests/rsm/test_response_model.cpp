#include <gtest/gtest.h>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/rsm/response_model.hpp"
#include "test_support.hpp"

namespace {

using sagmill::rsm::load_model;

// Eq. (13) evaluated term by term, independently of the model file machinery.
double eq13(double number, double size) {
  return 1.52698 + 8.785e-6 * number + 3.25734e-4 * size + 2.2246e-8 * number * size -
         3.79146e-10 * number * number + 1.69618e-7 * size * size;
}

TEST(ResponseModel, PaperModelFileReproducesEq13) {
  const auto m = load_model(sagmill::test::data_path("models/paper-eq13.json"));
  for (const auto& [n, s] : {std::pair{9000.0, 60.0}, {7000.0, 65.0}, {7500.0, 90.0}}) {
    EXPECT_NEAR(m.predict({{"number", n}, {"size_mm", s}}), eq13(n, s), 1e-14);
  }
  // The paper's text agrees with its equation at (9000, 60): 1.6075 rad/s.
  EXPECT_NEAR(m.predict({{"number", 9000.0}, {"size_mm", 60.0}}), 1.6075, 5e-5);
  EXPECT_TRUE(m.inside_design_region({{"number", 9000.0}, {"size_mm", 60.0}}));
  EXPECT_FALSE(m.inside_design_region({{"number", 20000.0}, {"size_mm", 60.0}}));
}

TEST(ResponseModel, MissingOrUnknownFactorIsAnError) {
  const auto m = load_model(sagmill::test::data_path("models/paper-eq13.json"));
  EXPECT_THROW(m.predict({{"number", 9000.0}}), sagmill::InputError);
  EXPECT_THROW(m.predict({{"number", 9000.0}, {"size_mm", 60.0}, {"speed", 1.0}}),
               sagmill::InputError);
}

TEST(ResponseModel, TermKeysParseAgainstFactors) {
  const std::vector<sagmill::rsm::Factor> f{{"a", 0, 1}, {"b", 0, 1}};
  EXPECT_EQ(sagmill::rsm::parse_term("a*b", f).powers, (std::vector<int>{1, 1}));
  EXPECT_EQ(sagmill::rsm::parse_term("b^2", f).powers, (std::vector<int>{0, 2}));
  EXPECT_EQ(sagmill::rsm::parse_term("intercept", f).powers, (std::vector<int>{0, 0}));
  EXPECT_THROW(sagmill::rsm::parse_term("c", f), sagmill::InputError);
  EXPECT_THROW(sagmill::rsm::parse_term("a^x", f), sagmill::InputError);
}

TEST(ResponseModel, MalformedFilesAreRejected) {
  sagmill::test::TempDir dir;
  const auto write = [&](const std::string& text) {
    sagmill::io::write_file_atomically(dir / "m.json", text);
    return dir / "m.json";
  };
  const std::string head =
      "{\"format\": \"sagmill-rsm-model\", \"format_version\": 1, \"model_order\": \"linear\", ";
  EXPECT_THROW(load_model(write("{not json")), sagmill::InputError);
  EXPECT_THROW(load_model(write(head + "\"coefficients\": {\"intercept\": 1}}")),
               sagmill::InputError);
  EXPECT_THROW(load_model(write(head + "\"factors\": [{\"name\": \"a\", \"low\": 1, \"high\": 0}],"
                                       " \"coefficients\": {\"intercept\": 0, \"a\": 1}}")),
               sagmill::InputError);
  EXPECT_THROW(load_model(write(head + "\"factors\": [{\"name\": \"a\", \"low\": 0, \"high\": 1}],"
                                       " \"coefficients\": {\"intercept\": 0, \"z\": 1}}")),
               sagmill::InputError);
  // The smallest valid file reads.
  EXPECT_NO_THROW(load_model(write(head + "\"factors\": [{\"name\": \"a\", \"low\": 0, "
                                          "\"high\": 1}], \"coefficients\": {\"intercept\": 0, "
                                          "\"a\": 1}}")));
}

// --- untrusted model files (issue 18) ---------------------------------------------------------

std::string eq13_text() {
  return sagmill::io::read_file(sagmill::test::data_path("models/paper-eq13.json"));
}

std::string error_for(const std::string& text) {
  return sagmill::test::error_of([&] { sagmill::rsm::parse_model(text, "m.json"); });
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(ModelFile, AnotherFormatOrVersionIsRefused) {
  const std::string t = eq13_text();
  EXPECT_EQ(error_for(t), "");
  EXPECT_NE(error_for(replaced(t, "\"sagmill-rsm-model\"", "\"x\"")).find("'format'"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"format_version\": 1", "\"format_version\": 2"))
                .find("this build reads version 1"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"format_version\": 1,", "")).find("format_version"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"format_version\": 1", "\"format_version\": 1.5"))
                .find("format_version"),
            std::string::npos);
}

TEST(ModelFile, ADuplicateKeyAnywhereIsRefused) {
  const std::string t = eq13_text();
  EXPECT_NE(error_for(replaced(t, "\"intercept\": 1.52698,",
                               "\"intercept\": 1.52698, "
                               "\"intercept\": 2,"))
                .find("duplicate key 'intercept'"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"low\": 50.0,", "\"low\": 50.0, \"low\": 40.0,"))
                .find("duplicate key 'low'"),
            std::string::npos);
  // The same name in two different objects is fine.
  EXPECT_EQ(
      error_for(replaced(t, "\"model_order\"", "\"extra\": {\"factors\": 1}, \"model_order\"")),
      "");
}

TEST(ModelFile, EveryTermOfTheOrderExactlyOnce) {
  const std::string t = eq13_text();
  EXPECT_NE(error_for(replaced(t, "\"number^2\": -3.79146e-10,", ""))
                .find("the term 'number^2' of a quadratic model is missing"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"size_mm*number\"", "\"number*size_mm*size_mm\""))
                .find("not a term of a quadratic model"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"size_mm*number\": 2.2246e-8,",
                               "\"size_mm*number\": 2.2246e-8, \"number*size_mm\": 1,"))
                .find("are the same term"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"quadratic\"", "\"linear\"")).find("not a term of a linear"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"model_order\": \"quadratic\",", "")).find("model_order"),
            std::string::npos);
  EXPECT_NE(error_for(replaced(t, "\"number^2\"", "\"number^99999999999\"")).find("exponent"),
            std::string::npos);
}

TEST(ModelFile, FactorNamesThatBreakTermKeysAreRefused) {
  for (const std::string name : {"u^2", "a*b", "intercept", ""}) {
    EXPECT_THROW(sagmill::rsm::check_factor_name(name), sagmill::InputError) << name;
  }
  EXPECT_NO_THROW(sagmill::rsm::check_factor_name("size_mm"));
  const std::string t = eq13_text();
  EXPECT_NE(error_for(replaced(t, "{\"name\": \"number\"", "{\"name\": \"size_mm\"")).find("twice"),
            std::string::npos);
}

TEST(ModelFile, APredictionThatOverflowsIsRefused) {
  const auto m = sagmill::rsm::parse_model(eq13_text(), "eq13");
  EXPECT_THROW(m.predict({{"number", 1e300}, {"size_mm", 60.0}}), sagmill::InputError);
}

// Found by tests/fuzz/fuzz_model: a number beyond a double is not a parse_error to the JSON
// parser but an out_of_range, which escaped as an unknown exception.
TEST(ModelFile, ANumberBeyondADoubleIsInvalidJson) {
  const std::string e = error_for(replaced(eq13_text(), "\"low\": 50.0", "\"low\": 50.1e308"));
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
}

}  // namespace
