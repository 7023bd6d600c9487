// Statistics used by the DEM probes: batch means, steady-state detection, log histogram.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sagmill/dem/measure/batch_means.hpp"
#include "sagmill/dem/measure/log_histogram.hpp"
#include "sagmill/dem/measure/steady_state.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::dem;

TEST(BatchMeans, ConstantSeriesHasZeroError) {
  const auto r = batch_means(std::vector<double>(1000, 3.5), 10);
  EXPECT_DOUBLE_EQ(r.mean, 3.5);
  EXPECT_DOUBLE_EQ(r.standard_error, 0.0);
  EXPECT_EQ(r.batches, 10u);
}

TEST(BatchMeans, MatchesTheoryForIndependentAndCorrelatedSamples) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t n = 200000;
  std::vector<double> iid(n), ar(n);
  const double phi = 0.9;
  double x = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    iid[i] = normal(rng);
    x = phi * x + std::sqrt(1 - phi * phi) * normal(rng);  // stationary variance 1
    ar[i] = x;
  }
  // Independent: σ/√n.
  const auto r1 = batch_means(iid, 20);
  EXPECT_NEAR(r1.standard_error / (1.0 / std::sqrt(double(n))), 1.0, 0.4);
  // AR(1): the variance of the mean is σ²(1+φ)/((1−φ) n) for large n.
  const auto r2 = batch_means(ar, 20);
  const double theory = std::sqrt((1 + phi) / (1 - phi) / double(n));
  EXPECT_NEAR(r2.standard_error / theory, 1.0, 0.4);
  EXPECT_GT(r2.standard_error, 3.0 / std::sqrt(double(n)));  // naive σ/√n would be 4.4× too small
}

TEST(BatchMeans, TooFewSamplesGiveMeanWithoutError) {
  const auto r = batch_means({1.0, 2.0, 3.0}, 10);
  EXPECT_DOUBLE_EQ(r.mean, 2.0);
  EXPECT_EQ(r.batches, 0u);
  EXPECT_EQ(batch_means({}, 10).samples, 0u);
}

TEST(SteadyState, DetectsEndOfTransientAndNotADrift) {
  SteadyStateDetector settling({0.5, 3, 0.02, 1e-12}, {"ke", "power"});
  SteadyStateDetector drifting({0.5, 3, 0.02, 1e-12}, {"ke"});
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 0.005;
    settling.add(t, {10.0 + 5.0 * std::exp(-t / 0.5), 0.0});
    drifting.add(t, {1.0 + t});
  }
  ASSERT_TRUE(settling.steady());
  // 3 windows of 0.5 s agree within 2 % once 5 e^{-t/0.5} has decayed: about t ≈ 3 s.
  EXPECT_GT(settling.steady_since_s(), 2.0);
  EXPECT_LT(settling.steady_since_s(), 4.5);
  EXPECT_FALSE(drifting.steady());
  EXPECT_GT(drifting.last_relative_spread().at(0), 0.02);
}

TEST(SteadyState, RejectsBadSettings) {
  EXPECT_THROW(SteadyStateDetector({0.0, 3, 0.02, 0.0}, {"a"}), sagmill::InputError);
  EXPECT_THROW(SteadyStateDetector({1.0, 1, 0.02, 0.0}, {"a"}), sagmill::InputError);
}

TEST(LogHistogram, BinsAreLogSpacedAndCountEverything) {
  LogHistogram h(1e-6, 1.0, 6);
  EXPECT_NEAR(h.lower_edge(0), 1e-6, 1e-18);
  EXPECT_NEAR(h.lower_edge(3), 1e-3, 1e-15);
  EXPECT_NEAR(h.upper_edge(5), 1.0, 1e-12);
  h.add(2e-6);
  h.add(5e-4);
  h.add(0.5, 2.0);
  h.add(1e-9);
  h.add(0.0);
  h.add(10.0);
  EXPECT_DOUBLE_EQ(h.count(0), 1.0);
  EXPECT_DOUBLE_EQ(h.count(2), 1.0);
  EXPECT_DOUBLE_EQ(h.count(5), 2.0);
  EXPECT_DOUBLE_EQ(h.underflow(), 2.0);
  EXPECT_DOUBLE_EQ(h.overflow(), 1.0);
  EXPECT_DOUBLE_EQ(h.total(), 7.0);
  LogHistogram other(1e-6, 1.0, 6);
  other.add(2e-6);
  h.merge(other);
  EXPECT_DOUBLE_EQ(h.count(0), 2.0);
  EXPECT_THROW(LogHistogram(0.0, 1.0, 3), sagmill::InputError);
}

}  // namespace
