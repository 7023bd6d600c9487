// The discrete control laws against Eqs. (24)-(29) evaluated by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sagmill/control/speed_controller.hpp"
#include "sagmill/io/error.hpp"

namespace {

using namespace sagmill::control;

ControllerParams paper(ControllerKind kind) {
  ControllerParams p;
  p.kind = kind;
  p.smc = {10.0, 5.0, 0.1, 1.0};
  p.pi = {0.1, 2.0};
  p.model_gain = 480.0;
  p.output_limit_a = 20.0;
  p.sample_period_s = 1e-4;
  return p;
}

TEST(SpeedController, TwoStepsOfEachReachingLawMatchEq29) {
  const double M = 480.0, Ts = 1e-4, c = 10.0, k = 5.0, eps = 0.1;
  for (auto kind : {ControllerKind::kTraditional, ControllerKind::kImproved}) {
    SpeedController ctl(paper(kind));
    ctl.reset(20.0, 0.0);
    const bool improved = kind == ControllerKind::kImproved;
    // Sample 0: x1 = 28, x2 = 0 (starts from a steady speed), s = c x1 > 0.
    double x1 = 28.0, x2 = 0.0, s = c * x1 + x2;
    double iq = Ts / M * ((eps + (improved ? x1 * x1 : 0.0)) * 1.0 + k * s + c * x2);
    EXPECT_NEAR(ctl.update(48.0, 20.0), iq, 1e-15);
    EXPECT_NEAR(ctl.trace().surface, s, 1e-12);
    // Sample 1: the speed rose by 1 rad/s: x2 = -1/Ts, s < 0.
    x1 = 27.0;
    x2 = -1.0 / Ts;
    s = c * x1 + x2;
    ASSERT_LT(s, 0.0);
    iq += Ts / M * ((eps + (improved ? x1 * x1 : 0.0)) * -1.0 + k * s + c * x2);
    EXPECT_NEAR(ctl.update(48.0, 21.0), iq, 1e-13);
  }
}

TEST(SpeedController, BoundaryLayerIsLinearInsideTheLayer) {
  auto p = paper(ControllerKind::kBoundaryLayer);
  p.smc.boundary_layer = 100.0;
  SpeedController ctl(p);
  ctl.reset(47.0, 0.0);
  const double x1 = 1.0, s = 10.0 * x1;  // |s| < phi: sat(s/phi) = s/phi
  const double expected = 1e-4 / 480.0 * ((0.1 + x1 * x1) * s / 100.0 + 5.0 * s);
  EXPECT_NEAR(ctl.update(48.0, 47.0), expected, 1e-15);
}

TEST(SpeedController, SmcOutputIsClampedWithoutWindup) {
  auto p = paper(ControllerKind::kImproved);
  p.output_limit_a = 0.5;
  SpeedController ctl(p);
  ctl.reset(0.0, 0.0);
  for (int i = 0; i < 2000; ++i)
    ctl.update(100.0, 0.0);  // plant not moving: large error
  EXPECT_EQ(ctl.trace().output, 0.5);
  EXPECT_TRUE(ctl.trace().saturated);
  // The error reverses: the very next output leaves the limit.
  EXPECT_LT(ctl.update(100.0, 101.0), 0.5);
}

TEST(SpeedController, PiIntegratorFreezesWhileSaturated) {
  auto p = paper(ControllerKind::kPi);
  p.output_limit_a = 1.0;
  SpeedController ctl(p);
  ctl.reset(0.0, 0.0);
  for (int i = 0; i < 5000; ++i)
    EXPECT_EQ(ctl.update(50.0, 0.0), 1.0);
  // Without anti-windup the integral would be ki Ts 5000 * 50 = 50 A here.
  const double out = ctl.update(50.0, 60.0);  // e = -10
  EXPECT_LT(out, 0.0);
  EXPECT_GE(out, -1.0);
}

TEST(SpeedController, PiIsProportionalPlusIntegral) {
  SpeedController ctl(paper(ControllerKind::kPi));
  ctl.reset(40.0, 0.0);
  EXPECT_NEAR(ctl.update(48.0, 40.0), 0.1 * 8.0 + 2.0 * 1e-4 * 8.0, 1e-15);
  EXPECT_NEAR(ctl.update(48.0, 42.0), 0.1 * 6.0 + 2.0 * 1e-4 * 14.0, 1e-15);
}

TEST(SpeedController, StartIsBumplessForEveryLaw) {
  for (auto kind : {ControllerKind::kTraditional, ControllerKind::kImproved,
                    ControllerKind::kBoundaryLayer, ControllerKind::kPi}) {
    SpeedController ctl(paper(kind));
    ctl.reset(48.0, 1.5);  // at the target, carrying a load with 1.5 A
    EXPECT_NEAR(ctl.update(48.0, 48.0), 1.5, 1e-6) << to_string(kind);
  }
}

TEST(SpeedController, BadNamesAndParametersAreInputErrors) {
  try {
    controller_from_string("improvd");
    FAIL();
  } catch (const sagmill::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"improved\""), std::string::npos);
  }
  EXPECT_EQ(controller_from_string("boundary_layer"), ControllerKind::kBoundaryLayer);
  auto p = paper(ControllerKind::kImproved);
  p.sample_period_s = 0.0;
  EXPECT_THROW(SpeedController{p}, sagmill::InputError);
  p = paper(ControllerKind::kTraditional);
  p.smc.k = -1.0;
  EXPECT_THROW(SpeedController{p}, sagmill::InputError);
}

}  // namespace
