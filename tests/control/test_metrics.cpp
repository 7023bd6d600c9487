// Response metrics on synthetic series with closed-form values.
#include <gtest/gtest.h>

#include <cmath>

#include "sagmill/control/metrics.hpp"

namespace {

using namespace sagmill::control;

TimeSeries first_order(double w0, double tau, double T, double dt) {
  TimeSeries s;
  const auto n = static_cast<std::size_t>(std::llround(T / dt));
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    s.t.push_back(t);
    s.speed.push_back(w0 * (1.0 - std::exp(-t / tau)));
    s.target.push_back(w0);
    s.iq.push_back(std::exp(-t / tau));
  }
  return s;
}

TEST(Metrics, FirstOrderResponse) {
  const double w0 = 50.0, tau = 0.1, T = 2.0, dt = 1e-5;
  const auto m = compute_metrics(first_order(w0, tau, T, dt), MetricsOptions{});
  EXPECT_NEAR(m.settling_time_s, tau * std::log(50.0), 2 * dt);  // 2 % band
  EXPECT_NEAR(m.rise_time_s, tau * std::log(9.0), 2 * dt);       // 10 % -> 90 %
  EXPECT_EQ(m.overshoot_pct, 0.0);
  const double decay = std::exp(-T / tau);
  EXPECT_NEAR(m.iae, w0 * tau * (1 - decay), 1e-6);
  EXPECT_NEAR(m.ise, w0 * w0 * tau / 2 * (1 - decay * decay), 1e-5);
  EXPECT_NEAR(m.itae, w0 * tau * tau * (1 - decay * (1 + T / tau)), 1e-6);
  EXPECT_NEAR(m.control_effort, tau / 2 * (1 - decay * decay), 1e-8);
  EXPECT_NEAR(m.chattering_pp, w0 * (std::exp(-(T - 0.2) / tau) - decay), 1e-9);
  EXPECT_TRUE(std::isnan(m.recovery_time_s));
}

TEST(Metrics, OvershootFromAboveAndSteadyStateError) {
  TimeSeries s;
  // From 60 down to a 50 target, undershooting to 48, then settling at 49.5.
  const double pts[][2] = {{0.0, 60.0}, {0.1, 55.0}, {0.2, 48.0}, {0.3, 49.5}, {2.0, 49.5}};
  for (const auto& p : pts) {
    s.t.push_back(p[0]);
    s.speed.push_back(p[1]);
    s.target.push_back(50.0);
    s.iq.push_back(0.0);
  }
  MetricsOptions o;
  o.band_fraction = 0.02;  // 1 rad/s
  const auto m = compute_metrics(s, o);
  EXPECT_NEAR(m.overshoot_pct, 100.0 * 2.0 / 10.0, 1e-12);
  EXPECT_EQ(m.settling_time_s, 0.3);
  EXPECT_NEAR(m.steady_state_error, 0.5, 1e-12);
  EXPECT_EQ(m.chattering_pp, 0.0);
}

TEST(Metrics, RecoveryAfterADisturbance) {
  TimeSeries s;
  for (int i = 0; i <= 300; ++i) {
    const double t = i * 0.01;
    s.t.push_back(t);
    // At target until 1 s, a dip of 2 rad/s decaying with tau = 0.1 s afterwards.
    s.speed.push_back(t < 1.0 ? 50.0 : 50.0 - 2.0 * std::exp(-(t - 1.0) / 0.1));
    s.target.push_back(50.0);
    s.iq.push_back(0.0);
  }
  MetricsOptions o;
  o.disturbance_time_s = 1.0;
  o.recovery_band_fraction = 0.002;  // 0.1 rad/s
  const auto m = compute_metrics(s, o);
  EXPECT_EQ(m.settling_time_s, 0.0);
  EXPECT_NEAR(m.disturbance_dip, 2.0, 1e-12);
  // 2 exp(-t/0.1) <= 0.1 from t = 0.1 ln 20 = 0.2996 s, first sample at 0.30 s.
  EXPECT_NEAR(m.recovery_time_s, 0.30, 1e-9);
}

}  // namespace
