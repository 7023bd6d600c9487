// Load torque shapes against their definitions.
#include <gtest/gtest.h>

#include "sagmill/control/load_torque.hpp"
#include "sagmill/io/error.hpp"

namespace {

using sagmill::InputError;
using sagmill::control::LoadKind;
using sagmill::control::LoadTorque;

TEST(LoadTorque, ConstantStepAndRamp) {
  const auto c = LoadTorque::constant(1.5);
  EXPECT_EQ(c.torque(0.0, 0.0), 1.5);
  EXPECT_EQ(c.torque(9.0, 100.0), 1.5);
  EXPECT_TRUE(c.breakpoints().empty());
  EXPECT_LT(c.disturbance_time(), 0.0);

  const auto s = LoadTorque::step(0.2, 2.0, 1.0);
  EXPECT_EQ(s.torque(0.999, 0.0), 0.2);
  EXPECT_EQ(s.torque(1.0, 0.0), 2.0);
  EXPECT_EQ(s.disturbance_time(), 1.0);
  EXPECT_EQ(s.breakpoints(), std::vector<double>{1.0});
  EXPECT_EQ(s.max_abs_torque(), 2.0);

  const auto r = LoadTorque::ramp(1.0, 3.0, 0.5, 1.5);
  EXPECT_EQ(r.torque(0.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(r.torque(1.0, 0.0), 2.0);
  EXPECT_EQ(r.torque(2.0, 0.0), 3.0);
  EXPECT_EQ(r.breakpoints().size(), 2u);
}

TEST(LoadTorque, TablesInterpolateLinearlyAndHoldOutside) {
  const auto tt = LoadTorque::table(LoadKind::kTableTime, {0.0, 1.0, 2.0}, {0.0, 2.0, 1.0}, "t");
  EXPECT_DOUBLE_EQ(tt.torque(0.25, 99.0), 0.5);
  EXPECT_DOUBLE_EQ(tt.torque(1.5, 0.0), 1.5);
  EXPECT_EQ(tt.torque(5.0, 0.0), 1.0);
  EXPECT_EQ(tt.d_torque_d_speed(0.5, 0.0), 0.0);
  const auto ts = LoadTorque::table(LoadKind::kTableSpeed, {0.0, 10.0}, {1.0, 3.0}, "w");
  EXPECT_DOUBLE_EQ(ts.torque(0.0, 5.0), 2.0);
  EXPECT_DOUBLE_EQ(ts.d_torque_d_speed(0.0, 5.0), 0.2);
  EXPECT_EQ(ts.d_torque_d_speed(0.0, 20.0), 0.0);
  EXPECT_EQ(ts.max_abs_torque(), 3.0);
}

TEST(LoadTorque, BadTablesAndShapesAreInputErrors) {
  EXPECT_THROW(LoadTorque::table(LoadKind::kTableTime, {0.0, 0.0}, {1.0, 2.0}, "x"), InputError);
  EXPECT_THROW(LoadTorque::table(LoadKind::kTableTime, {0.0, 1.0}, {1.0}, "x"), InputError);
  EXPECT_THROW(LoadTorque::table(LoadKind::kTableTime, {-1.0, 1.0}, {1.0, 1.0}, "x"), InputError);
  EXPECT_THROW(LoadTorque::ramp(0.0, 1.0, 1.0, 1.0), InputError);
  EXPECT_THROW(LoadTorque::step(0.0, 1.0, -1.0), InputError);
}

}  // namespace
