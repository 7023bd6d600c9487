#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::analytic;

TEST(CriticalSpeed, CentripetalAccelerationEqualsGravity) {
  for (const double R : {0.25, 3.0, 6.0}) {
    const double wc = critical_speed_rad_s(R);
    EXPECT_NEAR(wc * wc * R, kStandardGravity, 1e-12);
    EXPECT_NEAR(critical_speed_rpm(R), wc * 60.0 / (2.0 * M_PI), 1e-12);
  }
}

TEST(CriticalSpeed, PaperRuleOfThumbIsWithinHalfAPercent) {
  for (const double R : {0.5, 3.0, 6.0}) {
    EXPECT_NEAR(paper_critical_speed_rpm(R) / critical_speed_rpm(R), 1.0, 5e-3);
  }
}

// The paper's Table 2 labels 1.28 rad/s "50 % n_c" and 1.64 rad/s "90 % n_c" for its
// Φ6 m drum. Computed: 1.28 rad/s is about 71 % of critical and 50 % would be about
// 0.90 rad/s. See docs/theory.md.
TEST(CriticalSpeed, PaperTable2PercentagesDoNotHoldForSixMetreDrum) {
  const double R = 3.0;
  const double low = fraction_of_critical(1.28, R);
  const double high = fraction_of_critical(1.64, R);
  EXPECT_GT(low, 0.70);
  EXPECT_LT(low, 0.72);
  EXPECT_GT(high, 0.90);
  EXPECT_LT(high, 0.92);
  EXPECT_GT(std::abs(low - 0.50), 0.2);  // the "50 %" label is off by more than 20 points
  // 50 % of critical is 0.904 rad/s, far below the swept range.
  EXPECT_NEAR(0.5 * critical_speed_rad_s(R), 0.904, 1e-3);
}

TEST(CriticalSpeed, RejectsNonPositiveRadius) {
  EXPECT_THROW(critical_speed_rad_s(0.0), sagmill::InputError);
  EXPECT_THROW(critical_speed_rad_s(-1.0), sagmill::InputError);
  EXPECT_THROW(critical_speed_rad_s(3.0, -9.8), sagmill::InputError);
  EXPECT_THROW(paper_critical_speed_rpm(0.0), sagmill::InputError);
}

}  // namespace
