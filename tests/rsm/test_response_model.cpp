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
  EXPECT_THROW(load_model(write("{not json")), sagmill::InputError);
  EXPECT_THROW(load_model(write("{\"coefficients\": {\"intercept\": 1}}")), sagmill::InputError);
  EXPECT_THROW(load_model(write("{\"factors\": [{\"name\": \"a\", \"low\": 1, \"high\": 0}],"
                                " \"coefficients\": {\"a\": 1}}")),
               sagmill::InputError);
  EXPECT_THROW(load_model(write("{\"factors\": [{\"name\": \"a\", \"low\": 0, \"high\": 1}],"
                                " \"coefficients\": {\"z\": 1}}")),
               sagmill::InputError);
}

}  // namespace
