// What the paper's Table 3 (ANOVA of Eq. 13) implies, computed with the same F
// distribution sag_fit uses. docs/rsm.md quotes these numbers; this test keeps them honest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "sagmill/rsm/fit.hpp"

namespace {

using sagmill::rsm::f_upper_tail;

struct Table3Row {
  const char* source;
  double ss;
  int df;
  double f;  // printed
  double p;  // printed
};

// As printed (the column headed "Standard Deviation" holds SS/df).
constexpr Table3Row kTable3[] = {
    {"Model", 1.449e-3, 5, 3.40, 0.0470},   {"A", 8.091e-4, 1, 9.50, 0.0116},
    {"B", 4.005e-4, 1, 4.70, 0.0453},       {"AB", 1.622e-4, 1, 1.91, 0.0475},
    {"A^2", 8.377e-7, 1, 9.838e-3, 0.0922}, {"B^2", 1.092e-5, 1, 0.13, 0.0277}};
constexpr double kResidualSs = 8.514e-3;   // printed with 1 df
constexpr double kLackOfFitSs = 2.300e-3;  // printed with 1 df

TEST(PaperTable3, PrintedResidualCannotGiveThePrintedF) {
  // With the printed residual (8.514e-3 on 1 df) the model F would be 0.034, not 3.40.
  const double f_model = (1.449e-3 / 5) / (kResidualSs / 1);
  EXPECT_NEAR(f_model, 0.0340, 5e-5);
  // A residual mean square of 8.514e-5 (the printed 8.514e-3 / 100) reproduces every
  // printed F to its printed digits (half a unit in the last digit, or 0.1 %).
  for (const auto& r : kTable3) {
    const double f = (r.ss / r.df) / 8.514e-5;
    EXPECT_NEAR(f, r.f, std::max(r.f >= 0.1 ? 0.005 : 0.0, 1e-3 * r.f)) << r.source;
  }
  // … and the model's and A's p values fit 10 residual degrees of freedom (16 runs).
  EXPECT_NEAR(*f_upper_tail(3.40, 5, 10), 0.0471, 1e-4);
  EXPECT_NEAR(*f_upper_tail(9.50, 1, 10), 0.0116, 1e-4);
  // With the printed single residual df, A's F = 9.50 would have p = 0.200.
  EXPECT_NEAR(*f_upper_tail(9.50, 1, 1), 0.1997, 1e-4);
  // A residual SS of 8.514e-4 on 10 df is what the F column implies: R² would be 0.63.
  EXPECT_NEAR(1.449e-3 / (1.449e-3 + 8.514e-4), 0.630, 1e-3);
  // Lack of fit can never exceed the residual it is part of (2.300e-3 > 8.514e-4).
  EXPECT_GT(kLackOfFitSs, 8.514e-4);
}

TEST(PaperTable3, SeveralPrintedPValuesAreImpossibleForTheirF) {
  // At 10 residual df: B's p is 0.0554 (printed 0.0453) …
  EXPECT_NEAR(*f_upper_tail(4.70, 1, 10), 0.0554, 1e-4);
  // … AB, A² and B² cannot reach the printed p for any residual df: for one numerator
  // df the p value of a fixed F falls with the residual df towards its chi-square limit.
  for (const auto& [f, printed, bound] :
       {std::tuple{1.91, 0.0475, 0.1669}, {9.838e-3, 0.0922, 0.9209}, {0.13, 0.0277, 0.7184}}) {
    double lowest = 1.0;
    for (int df = 1; df <= 100000; df += (df < 100 ? 1 : 997)) {
      lowest = std::min(lowest, *f_upper_tail(f, 1, df));
    }
    EXPECT_NEAR(lowest, bound, 2e-4) << f;
    EXPECT_GT(lowest, 3.0 * printed) << f;
  }
  EXPECT_NEAR(*f_upper_tail(9.838e-3, 1, 10), 0.9230, 1e-4);  // printed 0.0922
  EXPECT_NEAR(*f_upper_tail(0.13, 1, 10), 0.7259, 1e-4);      // printed 0.0277
  EXPECT_NEAR(*f_upper_tail(1.91, 1, 10), 0.1971, 1e-4);      // printed 0.0475
}

}  // namespace
