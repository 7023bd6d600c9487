// Canonical analysis, the optimum search, intervals and the model file round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "model_file_keys.hpp"
#include "rsm_test_data.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/rsm/canonical.hpp"
#include "sagmill/rsm/prediction.hpp"
#include "sagmill/rsm/report.hpp"
#include "test_support.hpp"

namespace {

using namespace sagmill::rsm;
using testdata::design;

// y over a 5 × 5 grid in coded units a, b ∈ {−1, −0.5, 0, 0.5, 1} (factor ranges −1…1,
// so coded = actual), plus a tiny deterministic wiggle so intervals exist.
DesignData coded_grid(double (*f)(double, double), double noise = 1e-4) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "a,b,y\n";
  int i = 0;
  for (int u = -2; u <= 2; ++u) {
    for (int v = -2; v <= 2; ++v) {
      csv << u / 2.0 << ',' << v / 2.0 << ',' << f(u / 2.0, v / 2.0) + noise * testdata::wiggle(i++)
          << '\n';
    }
  }
  return design(csv.str(), {"a", "b"});
}

// Brute-force best of the fitted surface on a fine grid: independent of NLopt.
double grid_best(const ResponseSurfaceFit& fit, double sign) {
  double best = -INFINITY;
  for (int u = 0; u <= 400; ++u) {
    for (int v = 0; v <= 400; ++v) {
      Eigen::Vector2d z(-1.0 + u / 200.0, -1.0 + v / 200.0);
      best = std::max(best, sign * fit.predict_coded(z));
    }
  }
  return sign * best;
}

TEST(RsmCanonical, MaximumInsideTheRegion) {
  const auto d = coded_grid(
      [](double a, double b) { return 10.0 - (a - 0.2) * (a - 0.2) - 2.0 * (b + 0.3) * (b + 0.3); },
      0.0);
  const auto fit = fit_response_surface(d, ModelOrder::quadratic);
  const auto c = canonical_analysis(fit);
  ASSERT_TRUE(c.available);
  EXPECT_EQ(c.nature, "maximum");
  EXPECT_NEAR(c.stationary_coded(0), 0.2, 1e-10);
  EXPECT_NEAR(c.stationary_coded(1), -0.3, 1e-10);
  EXPECT_NEAR(c.predicted, 10.0, 1e-10);
  EXPECT_TRUE(c.inside_design_region);
  EXPECT_NEAR(c.eigenvalues(0), -2.0, 1e-10);
  EXPECT_NEAR(c.eigenvalues(1), -1.0, 1e-10);
  const auto o = find_optimum(fit, Goal::maximize);
  EXPECT_NEAR(o.coded(0), 0.2, 1e-6);
  EXPECT_NEAR(o.coded(1), -0.3, 1e-6);
  EXPECT_FALSE(o.on_boundary);
  EXPECT_NEAR(o.predicted, 10.0, 1e-10);
}

TEST(RsmCanonical, SaddleAndMinimumAndRidge) {
  const auto saddle =
      fit_response_surface(coded_grid([](double a, double b) {
                             return 1.0 + 0.3 * a + a * a - 2.0 * b * b + 0.5 * a * b;
                           }),
                           ModelOrder::quadratic);
  const auto cs = canonical_analysis(saddle);
  EXPECT_EQ(cs.nature, "saddle");
  // Best inside the box of a saddle lies on the boundary; compare with a brute-force grid.
  for (const auto goal : {Goal::maximize, Goal::minimize}) {
    const auto o = find_optimum(saddle, goal);
    const double sign = goal == Goal::maximize ? 1.0 : -1.0;
    EXPECT_TRUE(o.on_boundary);
    EXPECT_GE(sign * o.predicted, sign * grid_best(saddle, sign) - 1e-9);
    ASSERT_TRUE(o.interval);
    EXPECT_LT(o.interval->ci_low, o.predicted);
    EXPECT_GT(o.interval->pi_high, o.interval->ci_high);
  }
  const auto minimum = fit_response_surface(
      coded_grid([](double a, double b) { return a * a + 3.0 * b * b - 0.4 * b; }),
      ModelOrder::quadratic);
  EXPECT_EQ(canonical_analysis(minimum).nature, "minimum");
  // Eigenvalues −1 and −0.01: below 0.1 × max |λ|, a ridge.
  const auto ridge = fit_response_surface(
      coded_grid([](double a, double b) { return -a * a - 0.01 * b * b + 0.5 * b; }),
      ModelOrder::quadratic);
  const auto cr = canonical_analysis(ridge);
  EXPECT_EQ(cr.nature, "ridge");
  EXPECT_NE(cr.note.find("1 eigenvalue(s) below"), std::string::npos);
  EXPECT_EQ(canonical_analysis(ridge, 0.001).nature, "maximum");
  EXPECT_FALSE(
      canonical_analysis(fit_response_surface(coded_grid([](double a, double b) { return a + b; }),
                                              ModelOrder::linear))
          .available);
}

TEST(RsmCanonical, ChemicalProcessStationaryPointMatchesTheTextbook) {
  // Montgomery: x1 = 0.389, x2 = 0.306 in ±5-unit coding (time 86.95 min, 176.53 °F),
  // ŷ = 80.21; eigenvalues −1.4141, −0.9634 in that coding (ours: × (7.07/5)²).
  const auto fit = fit_response_surface(
      design(testdata::chem_react_csv(), {"time", "temp"}, "yield"), ModelOrder::quadratic);
  const auto c = canonical_analysis(fit);
  EXPECT_EQ(c.nature, "maximum");
  EXPECT_NEAR(c.stationary_actual(0), 85.0 + 5.0 * 0.389, 0.005);
  EXPECT_NEAR(c.stationary_actual(1), 175.0 + 5.0 * 0.306, 0.005);
  EXPECT_NEAR(c.predicted, 80.21, 0.005);
  const double s = std::pow(7.07 / 5.0, 2);
  EXPECT_NEAR(c.eigenvalues(0), -1.4141 * s, 1e-3);
  EXPECT_NEAR(c.eigenvalues(1), -0.9634 * s, 1e-3);
}

TEST(RsmPrediction, IntervalAtADesignPointUsesItsLeverage) {
  const auto fit = fit_response_surface(
      design(testdata::chem_react_csv(), {"time", "temp"}, "yield"), ModelOrder::quadratic);
  const Eigen::MatrixXd z = fit.data.coded();
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    const auto iv = fit_interval(fit, z.row(i).transpose(), 0.95);
    EXPECT_NEAR(iv.estimate, fit.fitted(i), 1e-10);
    EXPECT_NEAR(iv.se_fit, std::sqrt(fit.residual_ms() * fit.leverage(i)), 1e-12);
    const double t = t_critical(0.95, 7.0);
    EXPECT_NEAR(iv.ci_high - iv.ci_low, 2.0 * t * iv.se_fit, 1e-12);
    EXPECT_NEAR(iv.pi_high - iv.pi_low,
                2.0 * t * std::sqrt(fit.residual_ms() * (1.0 + fit.leverage(i))), 1e-12);
  }
  // t(0.975, 7) from tables: 2.3646.
  EXPECT_NEAR(t_critical(0.95, 7.0), 2.3646, 1e-4);
}

TEST(RsmModelFile, RoundTripPredictsAndGivesTheSameInterval) {
  AnalysisOptions opt;
  opt.generator = {{"tool", "test"}, {"version", "0"}, {"git_revision", "x"}, {"config_hash", "h"}};
  const auto a = analyse(design(testdata::chem_react_csv(), {"time", "temp"}, "yield"), opt);
  const auto j = model_json(a);
  for (const char* key : sagmill::rsm::testdata::kModelFileKeys) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["anova"].contains("type3"));
  EXPECT_TRUE(j["anova"].contains("type1"));
  EXPECT_EQ(j["anova"]["type3"]["time*temp"]["df"], 1);
  EXPECT_EQ(j["lack_of_fit"]["df"], 3);
  const auto m = model_from_json(nlohmann::json::parse(j.dump()), "round-trip");
  for (const auto& [t, T] : {std::pair{86.0, 176.0}, {80.0, 170.0}, {92.0, 181.0}}) {
    const std::map<std::string, double> at{{"time", t}, {"temp", T}};
    Eigen::Vector2d z((t - 85.0) / 7.07, (T - 175.0) / 7.07);
    const auto direct = fit_interval(a.fit, z, 0.9);
    const auto via_file = predict_with_interval(m, at, 0.9);
    EXPECT_NEAR(via_file.value, direct.estimate, 1e-10);
    ASSERT_TRUE(via_file.interval);
    EXPECT_NEAR(via_file.interval->ci_low, direct.ci_low, 1e-10);
    EXPECT_NEAR(via_file.interval->pi_high, direct.pi_high, 1e-10);
    EXPECT_EQ(via_file.interval->df, 7);
  }
  // Outside the data range: predicted, flagged.
  EXPECT_FALSE(predict_with_interval(m, {{"time", 100.0}, {"temp", 175.0}}).inside_design_region);
}

TEST(RsmModelFile, ThePaperModelHasNoIntervalAndSaysSo) {
  const auto m = load_model(sagmill::test::data_path("models/paper-eq13.json"));
  const auto p = predict_with_interval(m, {{"number", 9000.0}, {"size_mm", 60.0}});
  EXPECT_NEAR(p.value, testdata::eq13(9000.0, 60.0), 1e-14);
  EXPECT_FALSE(p.interval);
  EXPECT_NE(p.interval_note.find("no coefficient covariance"), std::string::npos);
}

TEST(RsmSettings, ParseNameValueLists) {
  const auto v = parse_settings("size_mm=60,number=9000");
  EXPECT_EQ(v.at("size_mm"), 60.0);
  EXPECT_EQ(v.at("number"), 9000.0);
  EXPECT_THROW(parse_settings("size_mm=6o"), sagmill::InputError);
  EXPECT_THROW(parse_settings("size_mm"), sagmill::InputError);
  EXPECT_THROW(parse_settings("a=1,a=2"), sagmill::InputError);
  EXPECT_THROW(parse_settings("a=nan"), sagmill::InputError);
}

TEST(RsmDesignData, BadTablesAreInputErrorsThatSayWhere) {
  auto message = [](const std::string& csv, std::vector<std::string> factors,
                    const std::string& response = "y") {
    try {
      design(csv, factors, response);
    } catch (const sagmill::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string good = "size_mm,number,y\n50,5000,1.5\n60,6000,1.6\n";
  const auto missing = message(good, {"size", "number"});
  EXPECT_NE(missing.find("no column 'size'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("size_mm, number, y"), std::string::npos) << missing;
  const auto cell = message("size_mm,number,y\n50,5000,1.5\n60,6k,1.6\n", {"size_mm", "number"});
  EXPECT_NE(cell.find("test.csv:3"), std::string::npos) << cell;
  EXPECT_NE(cell.find("column 2"), std::string::npos) << cell;
  EXPECT_NE(cell.find("'6k'"), std::string::npos) << cell;
  EXPECT_NE(message("a,b,y\n1,2,nan\n2,3,4\n", {"a", "b"}).find("got 'nan'"), std::string::npos);
  EXPECT_NE(message("a,b,y\n1,2,3\n,,\n", {"a", "b"}).find("test.csv:3"), std::string::npos);
  const auto constant = message("a,b,y\n1,2,3\n1,3,4\n1,4,4\n", {"a", "b"});
  EXPECT_NE(constant.find("factor 'a' is constant"), std::string::npos) << constant;
  EXPECT_NE(message(good, {"size_mm", "size_mm"}).find("listed twice"), std::string::npos);
  EXPECT_NE(message(good, {"size_mm", "y"}).find("both a factor and the response"),
            std::string::npos);
  // Rows with a status other than ok are left out before their cells are read.
  const auto d =
      design("a,b,y,status\n1,2,3,ok\n2,,,failed\n2,3,4,ok\n3,1,nan,diverged\n", {"a", "b"});
  EXPECT_EQ(d.runs(), 2u);
  EXPECT_EQ(d.rows_excluded, 2u);
  EXPECT_EQ(d.line, (std::vector<std::size_t>{2, 4}));
  EXPECT_NE(message("a,b,y,status\n1,2,3,failed\n", {"a", "b"}).find("no usable rows"),
            std::string::npos);
}

}  // namespace
