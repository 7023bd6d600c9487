// Validation of the paper's §2 trajectory model against its own defining equations and
// against an independent numerical integration of the free flight.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "sagmill/analytic/ball_trajectory.hpp"
#include "sagmill/analytic/critical_speed.hpp"
#include "sagmill/io/error.hpp"

namespace {

using sagmill::InputError;
using sagmill::analytic::ball_trajectory;
using sagmill::analytic::BallTrajectory;
using sagmill::analytic::critical_speed_rad_s;
constexpr double kG = sagmill::analytic::kStandardGravity;

std::vector<double> speeds_for(double radius) {
  const double wc = critical_speed_rad_s(radius, kG);
  std::vector<double> w;
  for (double f = 0.05; f < 0.999; f += 0.0437)
    w.push_back(f * wc);
  return w;
}

TEST(BallTrajectory, LandingPointLiesOnCircleAndParabola) {
  for (const double R : {0.5, 3.0, 6.1}) {
    for (const double w : speeds_for(R)) {
      const BallTrajectory t = ball_trajectory(R, w, 1.0, kG);
      const double a = t.detachment_angle_rad;
      const double v = t.launch_speed_m_s;
      const double x = t.landing_from_a.x, y = t.landing_from_a.y;
      // Eq. (3): the shell, in coordinates centred at A.
      const double circle = std::pow(x - R * std::sin(a), 2) + std::pow(y + R * std::cos(a), 2);
      EXPECT_NEAR(circle / (R * R), 1.0, 1e-12) << "R=" << R << " w=" << w;
      // Eq. (4): the parabola.
      const double parabola =
          x * std::tan(a) - kG * x * x / (2.0 * v * v * std::cos(a) * std::cos(a));
      EXPECT_NEAR(y, parabola, 1e-12 * R) << "R=" << R << " w=" << w;
      // B is the far intersection, not A itself.
      EXPECT_GT(x, 0.0);
    }
  }
}

TEST(BallTrajectory, DropHeightIsApexPlusDepthOfLanding) {
  for (const double w : speeds_for(3.0)) {
    const BallTrajectory t = ball_trajectory(3.0, w, 1.0, kG);
    EXPECT_NEAR(t.drop_height_m, std::abs(t.landing_from_a.y) + t.apex_from_a.y, 1e-14);
    const double s = std::sin(t.detachment_angle_rad), c = std::cos(t.detachment_angle_rad);
    EXPECT_NEAR(t.drop_height_m, 4.5 * 3.0 * s * s * c, 1e-12);
    // The apex is where the parabola's slope (Eq. 6) vanishes.
    const double v = t.launch_speed_m_s;
    const double slope = std::tan(t.detachment_angle_rad) - kG * t.apex_from_a.x / (v * v * c * c);
    EXPECT_NEAR(slope, 0.0, 1e-12);
  }
}

TEST(BallTrajectory, ImpactEnergyIsHalfMassSpeedSquaredOfBallisticFlight) {
  const double m = 4.2;
  for (const double w : speeds_for(3.0)) {
    const BallTrajectory t = ball_trajectory(3.0, w, m, kG);
    const double a = t.detachment_angle_rad, v = t.launch_speed_m_s;
    // Independent: velocity after the flight time from uniform gravity.
    const double vx = v * std::cos(a);
    const double vy = v * std::sin(a) - kG * t.flight_time_s;
    const double speed2 = vx * vx + vy * vy;
    EXPECT_NEAR(t.impact_energy_J, 0.5 * m * speed2, 1e-11 * (1.0 + t.impact_energy_J));
    EXPECT_NEAR(t.impact_energy_per_kg_J * m, t.impact_energy_J, 1e-12 * (1.0 + t.impact_energy_J));
    EXPECT_NEAR(t.impact_speed_m_s * t.impact_speed_m_s, speed2, 1e-11 * (1.0 + speed2));
    EXPECT_NEAR(t.impact_vy_m_s, -vy, 1e-11);
    EXPECT_NEAR(t.impact_vx_m_s, vx, 1e-14);
  }
}

// Classical RK4 on the state (x, y, vx, vy) under gravity alone, in the drum frame,
// stopped when the ball meets the shell again (bisection on the crossing step).
using State = std::array<double, 4>;

State rk4_step(const State& s, double h) {
  auto f = [](const State& q) { return State{q[2], q[3], 0.0, -kG}; };
  auto add = [](const State& a, const State& b, double k) {
    return State{a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2], a[3] + k * b[3]};
  };
  const State k1 = f(s);
  const State k2 = f(add(s, k1, 0.5 * h));
  const State k3 = f(add(s, k2, 0.5 * h));
  const State k4 = f(add(s, k3, h));
  State out;
  for (int i = 0; i < 4; ++i)
    out[i] = s[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return out;
}

sagmill::analytic::Point2 integrate_flight(double R, double w, double dt) {
  const double a = sagmill::analytic::detachment_angle_rad(R, w, kG);
  // Drum frame: A = (R sin a, R cos a), launched with the wall velocity ω ẑ × r.
  State s{R * std::sin(a), R * std::cos(a), 0.0, 0.0};
  s[2] = -w * s[1];
  s[3] = w * s[0];
  auto radius = [](const State& q) { return std::hypot(q[0], q[1]); };
  for (int i = 0; i < 10; ++i)
    s = rk4_step(s, dt);  // leave the shell first
  for (int i = 0; i < 10000000; ++i) {
    const State next = rk4_step(s, dt);
    if (radius(next) >= R) {
      double lo = 0.0, hi = dt;
      for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (radius(rk4_step(s, mid)) >= R ? hi : lo) = mid;
      }
      const State hit = rk4_step(s, hi);
      return {hit[0], hit[1]};
    }
    s = next;
  }
  ADD_FAILURE() << "the ball never met the shell";
  return {};
}

TEST(BallTrajectory, NumericalFreeFlightFromALandsAtB) {
  const double R = 3.0;
  for (const double w : {0.6, 1.0, 1.28, 1.5, 1.64, 1.75}) {
    const BallTrajectory t = ball_trajectory(R, w, 1.0, kG);
    const auto landed = integrate_flight(R, w, 1e-4);
    EXPECT_NEAR(landed.x, t.landing_drum.x, 1e-9 * R) << "w=" << w;
    EXPECT_NEAR(landed.y, t.landing_drum.y, 1e-9 * R) << "w=" << w;
  }
}

TEST(BallTrajectory, DrumFrameIsPaperFrameMirrored) {
  const BallTrajectory t = ball_trajectory(3.0, 1.5, 1.0, kG);
  EXPECT_GT(t.detachment_drum.x, 0.0);  // shoulder on the rising (+x) side for ω > 0
  EXPECT_DOUBLE_EQ(t.detachment_drum.x, -t.detachment_paper.x);
  EXPECT_DOUBLE_EQ(t.landing_drum.y, t.landing_paper.y);
  EXPECT_NEAR(std::hypot(t.landing_drum.x, t.landing_drum.y), 3.0, 1e-12);
  EXPECT_NEAR(t.detachment_polar_angle_rad, M_PI / 2 - t.detachment_angle_rad, 1e-12);
}

TEST(BallTrajectory, DetachmentAngleVanishesAtCriticalSpeed) {
  const double R = 3.0;
  const double wc = critical_speed_rad_s(R, kG);
  double previous = M_PI;
  for (const double f : {0.5, 0.9, 0.99, 0.9999, 1.0 - 1e-8}) {
    const double a = sagmill::analytic::detachment_angle_rad(R, f * wc, kG);
    EXPECT_LT(a, previous);
    previous = a;
  }
  EXPECT_LT(previous, 3e-4);  // α ≈ √(2·2e-8) = 2e-4 at 1 − 1e-8 of critical
  EXPECT_NEAR(sagmill::analytic::detachment_angle_rad(R, 0.0, kG), M_PI / 2, 1e-15);
}

TEST(BallTrajectory, RejectsInvalidInput) {
  const double wc = critical_speed_rad_s(3.0, kG);
  EXPECT_THROW(ball_trajectory(3.0, wc, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(3.0, 1.1 * wc, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(3.0, -0.1, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(0.0, 1.0, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(-3.0, 1.0, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(3.0, 1.0, 0.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(3.0, 1.0, 1.0, 0.0), InputError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ball_trajectory(nan, 1.0, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(3.0, nan, 1.0, kG), InputError);
  EXPECT_THROW(ball_trajectory(3.0, 1.0, inf, kG), InputError);
  EXPECT_THROW(ball_trajectory(inf, 1.0, 1.0, kG), InputError);
  try {
    ball_trajectory(3.0, 2.0, 1.0, kG);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("critical"), std::string::npos) << e.what();
  }
}

// Inputs at the edge of a double's range give no inf or NaN: refused (issue 18).
TEST(BallTrajectory, AnOverflowingResultIsAnInputError) {
  EXPECT_THROW(sagmill::analytic::ball_trajectory(3.0, 1e-320, 1.0, 9.81), sagmill::InputError);
  EXPECT_THROW(sagmill::analytic::ball_trajectory(3.0, 1.5, 1e308, 9.81), sagmill::InputError);
  EXPECT_NO_THROW(sagmill::analytic::ball_trajectory(3.0, 1.5, 1.0, 9.81));
}

}  // namespace
