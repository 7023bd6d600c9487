// The response-surface fit and its ANOVA, checked against independent computations.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "rsm_test_data.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/rsm/fit.hpp"
#include "sagmill/rsm/model_terms.hpp"

namespace {

using namespace sagmill::rsm;
using testdata::design;

double coefficient(const std::vector<Coefficient>& cs, const std::string& key) {
  for (const auto& c : cs) {
    if (c.key == key) return c.estimate;
  }
  ADD_FAILURE() << "no coefficient " << key;
  return NAN;
}

const AnovaRow& row(const std::vector<AnovaRow>& rows, const std::string& key) {
  for (const auto& r : rows) {
    if (r.key == key) return r;
  }
  throw std::runtime_error("no row " + key);
}

// Residual SS of an ordinary least-squares fit in actual units by SVD: an independent
// solver on an independently built matrix.
double rss_svd(const DesignData& d, const std::vector<Powers>& terms) {
  Eigen::MatrixXd x(d.x.rows(), static_cast<Eigen::Index>(terms.size()));
  for (Eigen::Index i = 0; i < d.x.rows(); ++i) {
    for (std::size_t t = 0; t < terms.size(); ++t) {
      double v = 1.0;
      for (std::size_t j = 0; j < terms[t].size(); ++j) {
        v *= std::pow(
            d.x(i, static_cast<Eigen::Index>(j)) - d.x.col(static_cast<Eigen::Index>(j)).mean(),
            terms[t][j]);
      }
      x(i, static_cast<Eigen::Index>(t)) = v;
    }
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(x, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return (d.y - x * svd.solve(d.y)).squaredNorm();
}

TEST(RsmFit, NoiseFreeQuadraticInRawUnitsIsRecoveredTo1e10) {
  const auto d = design(testdata::paper_grid_csv(testdata::eq13), {"size_mm", "number"});
  ASSERT_EQ(d.runs(), 11u * 21u);
  const auto fit = fit_response_surface(d, ModelOrder::quadratic);
  const std::vector<std::pair<std::string, double>> truth{
      {"intercept", 1.52698},        {"number", 8.785e-6},       {"size_mm", 3.25734e-4},
      {"size_mm*number", 2.2246e-8}, {"number^2", -3.79146e-10}, {"size_mm^2", 1.69618e-7}};
  for (const auto& [key, value] : truth) {
    EXPECT_NEAR(coefficient(fit.actual, key) / value, 1.0, 1e-10) << key;
  }
  EXPECT_NEAR(fit.stats.r2, 1.0, 1e-12);
  EXPECT_LT(fit.residual.ss, 1e-20 * fit.cor_total.ss + 1e-28);
}

TEST(RsmFit, NoiseFreeThreeFactorQuadraticIsRecovered) {
  // Counts to 15,000, sizes in mm and a speed in rad/s: very different scales.
  std::ostringstream csv;
  csv.precision(17);
  csv << "number,size_mm,speed,y\n";
  auto f = [](double n, double s, double w) {
    return 2.5 - 3.1e-5 * n + 0.012 * s - 0.7 * w + 4.4e-9 * n * s + 2.0e-5 * n * w -
           0.003 * s * w + 6.1e-10 * n * n - 9.0e-5 * s * s + 0.25 * w * w;
  };
  for (int n = 5000; n <= 15000; n += 2500) {
    for (int s = 50; s <= 100; s += 25) {
      for (double w : {1.28, 1.46, 1.64})
        csv << n << ',' << s << ',' << w << ',' << f(n, s, w) << '\n';
    }
  }
  const auto fit = fit_response_surface(design(csv.str(), {"number", "size_mm", "speed"}),
                                        ModelOrder::quadratic);
  const std::vector<std::pair<std::string, double>> truth{
      {"intercept", 2.5},        {"number", -3.1e-5},        {"size_mm", 0.012},
      {"speed", -0.7},           {"number*size_mm", 4.4e-9}, {"number*speed", 2.0e-5},
      {"size_mm*speed", -0.003}, {"number^2", 6.1e-10},      {"size_mm^2", -9.0e-5},
      {"speed^2", 0.25}};
  for (const auto& [key, value] : truth) {
    EXPECT_NEAR(coefficient(fit.actual, key) / value, 1.0, 1e-10) << key;
  }
}

TEST(RsmFit, CodedToActualMatchesDirectExpansion) {
  // One factor, z = (x − 3)/2: b0 + b1 z + b2 z² = b0 − 1.5 b1 + 2.25 b2
  //                                             + (b1/2 − 1.5 b2) x + (b2/4) x².
  const std::vector<Factor> f{{"x", 1.0, 5.0}};
  const auto t = coded_to_actual(model_terms(1, ModelOrder::quadratic), f);
  Eigen::Matrix3d expected;
  expected << 1, -1.5, 2.25, 0, 0.5, -1.5, 0, 0, 0.25;
  EXPECT_LT((t - expected).cwiseAbs().maxCoeff(), 1e-15);
}

class NoisyFit : public ::testing::Test {
 protected:
  void SetUp() override {
    int i = 0;
    const auto csv = testdata::paper_grid_csv(
        [&](double n, double s) { return testdata::eq13(n, s) + 0.004 * testdata::wiggle(i++); });
    data = design(csv, {"size_mm", "number"});
    fit = fit_response_surface(data, ModelOrder::quadratic);
  }
  DesignData data;
  ResponseSurfaceFit fit;
};

TEST_F(NoisyFit, SumsOfSquaresAddUp) {
  const double tol = 1e-12 * fit.cor_total.ss;
  EXPECT_NEAR(fit.model.ss + fit.residual.ss, fit.cor_total.ss, tol);
  double type1 = 0.0;
  for (const auto& r : fit.type1)
    type1 += r.ss;
  EXPECT_NEAR(type1, fit.model.ss, tol);
  double groups = 0.0;
  for (const auto& r : fit.type1_groups)
    groups += r.ss;
  EXPECT_NEAR(groups, fit.model.ss, tol);
  EXPECT_EQ(fit.model.df + fit.residual.df, fit.cor_total.df);
  EXPECT_EQ(fit.model.df, 5);
  // The last term's sequential and partial SS coincide.
  EXPECT_NEAR(fit.type1.back().ss, fit.type3.back().ss, 1e-12 * fit.cor_total.ss);
}

TEST_F(NoisyFit, PartialSumsOfSquaresEqualTheIncreaseInResidualWhenATermIsDropped) {
  const auto terms = model_terms(2, ModelOrder::quadratic);
  const double full = rss_svd(data, terms);
  EXPECT_NEAR(full, fit.residual.ss, 1e-10 * full);
  for (std::size_t t = 1; t < terms.size(); ++t) {
    auto reduced = terms;
    reduced.erase(reduced.begin() + static_cast<long>(t));
    const double expected = rss_svd(data, reduced) - full;
    const auto& r = row(fit.type3, term_key(terms[t], data.factors));
    EXPECT_NEAR(r.ss, expected, 1e-9 * fit.cor_total.ss) << r.key;
    // F of a one-df term is t² of its coefficient, and the p values agree.
    const auto& c = fit.coded[t];
    EXPECT_NEAR(*r.f, *c.t * *c.t, 1e-9 * *r.f);
    EXPECT_NEAR(*r.p, *c.p, 1e-12);
  }
  // The first sequential SS is that of a straight-line fit on size alone: Sxy²/Sxx.
  const Eigen::VectorXd xs = data.x.col(0).array() - data.x.col(0).mean();
  const Eigen::VectorXd ys = data.y.array() - data.y.mean();
  EXPECT_NEAR(fit.type1.front().ss, std::pow(xs.dot(ys), 2) / xs.squaredNorm(),
              1e-12 * fit.cor_total.ss);
}

TEST_F(NoisyFit, PressEqualsLeaveOneOutRefits) {
  const auto terms = model_terms(2, ModelOrder::quadratic);
  const Eigen::MatrixXd x = model_matrix(data.coded(), terms);
  double press = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::MatrixXd xi(x.rows() - 1, x.cols());
    Eigen::VectorXd yi(x.rows() - 1);
    for (Eigen::Index r = 0, k = 0; r < x.rows(); ++r) {
      if (r == i) continue;
      xi.row(k) = x.row(r);
      yi(k++) = data.y(r);
    }
    const Eigen::VectorXd b = xi.colPivHouseholderQr().solve(yi);
    press += std::pow(data.y(i) - x.row(i).dot(b), 2);
  }
  ASSERT_TRUE(fit.stats.press);
  EXPECT_NEAR(*fit.stats.press, press, 1e-10 * press);
  EXPECT_NEAR(*fit.stats.pred_r2, 1.0 - press / fit.cor_total.ss, 1e-12);
  const double n = static_cast<double>(data.runs());
  EXPECT_NEAR(fit.stats.adj_r2,
              1.0 - (fit.residual.ss / (n - 6.0)) / (fit.cor_total.ss / (n - 1.0)), 1e-12);
  EXPECT_NEAR(fit.stats.std_dev, std::sqrt(fit.residual.ss / (n - 6.0)), 1e-15);
  EXPECT_NEAR(fit.stats.cv_percent, 100.0 * fit.stats.std_dev / data.y.mean(), 1e-12);
  // Leverages sum to the number of terms.
  EXPECT_NEAR(fit.leverage.sum(), 6.0, 1e-10);
}

TEST(RsmDistributions, FAndTTailsMatchClosedForms) {
  // F(2, d): P(F > f) = (1 + 2f/d)^(−d/2).
  for (const double d2 : {1.0, 4.0, 7.0, 30.0}) {
    for (const double f : {0.1, 1.0, 3.4, 9.5}) {
      EXPECT_NEAR(*f_upper_tail(f, 2.0, d2), std::pow(1.0 + 2.0 * f / d2, -d2 / 2.0), 1e-13);
    }
  }
  // t(1) is Cauchy: P(|T| > t) = 1 − 2 atan(t)/π; t(2): 1 − t/√(2 + t²).
  for (const double t : {0.3, 1.0, 2.5, 12.0}) {
    EXPECT_NEAR(*t_two_sided(t, 1.0), 1.0 - 2.0 * std::atan(t) / M_PI, 1e-13);
    EXPECT_NEAR(*t_two_sided(-t, 2.0), 1.0 - t / std::sqrt(2.0 + t * t), 1e-13);
    // F(1, d) is the square of t(d).
    EXPECT_NEAR(*f_upper_tail(t * t, 1.0, 9.0), *t_two_sided(t, 9.0), 1e-13);
  }
  EXPECT_FALSE(f_upper_tail(1.0, 1.0, 0.0));
  EXPECT_NEAR(t_critical(0.95, 1.0), std::tan(M_PI * 0.475), 1e-10);
}

TEST(RsmFit, LackOfFitFromReplicatesMatchesTheTextbook) {
  // Montgomery's chemical process CCD: pure error from the 5 centre runs
  // 79.9, 80.3, 80.0, 79.7, 79.8 (mean 79.94) is 0.0016 + 0.1296 + 0.0036 + 0.0576 + 0.0196.
  const auto fit = fit_response_surface(
      design(testdata::chem_react_csv(), {"time", "temp"}, "yield"), ModelOrder::quadratic);
  EXPECT_NEAR(fit.pure_error.ss, 0.212, 1e-12);
  EXPECT_EQ(fit.pure_error.df, 4);
  ASSERT_TRUE(fit.lack_of_fit);
  EXPECT_EQ(fit.lack_of_fit->df, 3);  // 9 distinct points − 6 terms
  EXPECT_NEAR(fit.lack_of_fit->ss + fit.pure_error.ss, fit.residual.ss, 1e-12);
  // The textbook's ANOVA: SS model 28.2467 (5 df), residual 0.4964 (7), lack of fit 0.2844.
  EXPECT_NEAR(fit.model.ss, 28.2467, 1e-4);
  EXPECT_NEAR(fit.residual.ss, 0.4964, 1e-4);
  EXPECT_NEAR(fit.lack_of_fit->ss, 0.2844, 1e-4);
  EXPECT_NEAR(fit.stats.r2, 0.9827, 1e-4);
  const double f_lof = (fit.lack_of_fit->ss / 3.0) / (0.212 / 4.0);
  EXPECT_NEAR(*fit.lack_of_fit->f, f_lof, 1e-12);
  EXPECT_NEAR(*fit.lack_of_fit->p, *f_upper_tail(f_lof, 3.0, 4.0), 1e-13);
  // p values computed independently with SciPy (scipy.stats.f.sf) on the same data.
  EXPECT_NEAR(*fit.lack_of_fit->p, 0.28856398823359397, 1e-12);
  EXPECT_NEAR(*fit.model.f, 79.6686070248377, 1e-9);
  EXPECT_NEAR(*fit.model.p, 5.147030431390682e-06, 1e-15);
  // Coefficients in the textbook's coding (±1 at the factorial points, ±5 units): ours
  // code ±1 over the data (±7.07), so b_i scales by 5/7.07 and b_ii, b_ij by (5/7.07)².
  const double s = 5.0 / 7.07;
  EXPECT_NEAR(fit.coded[0].estimate, 79.940, 1e-3);
  EXPECT_NEAR(fit.coded[1].estimate * s, 0.995, 1e-3);
  EXPECT_NEAR(fit.coded[2].estimate * s, 0.515, 1e-3);
  EXPECT_NEAR(fit.coded[3].estimate * s * s, 0.250, 1e-3);
  EXPECT_NEAR(fit.coded[4].estimate * s * s, -1.376, 1e-3);
  EXPECT_NEAR(fit.coded[5].estimate * s * s, -1.001, 1e-3);
  EXPECT_TRUE(fit.warnings.empty()) << fit.warnings.front();
}

TEST(RsmFit, NoReplicatesMeansNoLackOfFitTestAndAWarning) {
  const auto fit = fit_response_surface(
      design(testdata::paper_grid_csv(testdata::eq13), {"size_mm", "number"}), ModelOrder::linear);
  EXPECT_FALSE(fit.lack_of_fit);
  EXPECT_EQ(fit.pure_error.df, 0);
  ASSERT_FALSE(fit.warnings.empty());
  EXPECT_NE(fit.warnings.front().find("no replicated design points"), std::string::npos);
}

TEST(RsmFit, LeverageOnePointsAndSaturatedModelsAreWarnedAbout) {
  // Six runs of a two-factor quadratic: saturated, every leverage 1.
  const auto fit =
      fit_response_surface(design("a,b,y\n0,0,1\n1,0,2\n0,1,3\n1,1,5\n2,0,4\n0,2,7\n", {"a", "b"}),
                           ModelOrder::quadratic);
  EXPECT_EQ(fit.residual.df, 0);
  EXPECT_FALSE(fit.stats.press);
  EXPECT_FALSE(fit.coded[1].std_error);
  EXPECT_FALSE(fit.model.f);
  std::string all;
  for (const auto& w : fit.warnings)
    all += w + "\n";
  EXPECT_NE(all.find("leverage 1 at CSV line(s) 2, 3, 4, 5, 6, 7"), std::string::npos) << all;
  EXPECT_NE(all.find("saturated"), std::string::npos) << all;
}

TEST(RsmFit, PredictedAndAdjustedR2DisagreementIsWarned) {
  // A linear trend with one wild run: adj R² and pred R² differ by more than 0.2.
  const auto fit = fit_response_surface(design("a,y\n0,0\n1,1\n2,2\n3,3\n4,4\n5,5\n10,40\n", {"a"}),
                                        ModelOrder::linear);
  ASSERT_TRUE(fit.stats.pred_r2);
  ASSERT_GT(std::fabs(*fit.stats.pred_r2 - fit.stats.adj_r2), 0.2);
  bool found = false;
  for (const auto& w : fit.warnings)
    found |= w.find("differ by more than 0.2") != std::string::npos;
  EXPECT_TRUE(found);
}

TEST(RsmFit, TooFewDistinctPointsOrAliasedTermsAreInputErrors) {
  // 5 distinct points (one replicated) cannot carry 6 terms.
  try {
    fit_response_surface(design("a,b,y\n0,0,1\n1,0,2\n0,1,3\n1,1,5\n2,0,4\n2,0,4.1\n", {"a", "b"}),
                         ModelOrder::quadratic);
    FAIL();
  } catch (const sagmill::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("6 terms but the data have only 5 distinct"),
              std::string::npos)
        << e.what();
  }
  // b = 2a: the two linear terms are aliased.
  const std::string collinear = "a,b,y\n0,0,1\n1,2,2\n2,4,3\n3,6,5\n4,8,4\n";
  try {
    fit_response_surface(design(collinear, {"a", "b"}), ModelOrder::linear);
    FAIL();
  } catch (const sagmill::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("aliased"), std::string::npos) << e.what();
  }
}

TEST(RsmFit, FitSummaryComparesOrders) {
  const auto d = design(testdata::chem_react_csv(), {"time", "temp"}, "yield");
  const auto s = summarize_orders(d);
  ASSERT_EQ(s.orders.size(), 3u);
  EXPECT_EQ(s.suggested, "Quadratic");
  // The orders' sequential SS add up to the quadratic model SS.
  double total = 0.0;
  for (const auto& o : s.orders)
    total += o.sequential.ss;
  const auto q = fit_response_surface(d, ModelOrder::quadratic);
  EXPECT_NEAR(total, q.model.ss, 1e-10);
  EXPECT_NEAR(s.orders[2].stats.r2, q.stats.r2, 1e-14);
  EXPECT_NEAR(s.residual.ss, q.residual.ss, 1e-12);
  // The linear model's lack of fit is the remaining residual beyond pure error.
  const auto lin = fit_response_surface(d, ModelOrder::linear);
  ASSERT_TRUE(s.orders[0].lack_of_fit);
  EXPECT_NEAR(s.orders[0].lack_of_fit->ss, lin.lack_of_fit->ss, 1e-12);
  EXPECT_NEAR(s.mean_vs_total.ss, 13.0 * std::pow(d.y.mean(), 2), 1e-9);
  // A one-factor design skips 2FI; a design too small for the quadratic marks it aliased.
  const auto small = summarize_orders(design("a,b,y\n0,0,1\n1,0,2\n0,1,3\n1,1,5\n", {"a", "b"}));
  ASSERT_EQ(small.orders.size(), 3u);
  EXPECT_FALSE(small.orders[1].aliased);
  EXPECT_TRUE(small.orders[2].aliased);
}

}  // namespace
